"""The light-grid room model (lib/lightgrid) and its four settings.

Every structural property the spec asks of a setting is proved here by
enumerating all 3^5 = 243 joint actions; the C library is also checked against
a small independent Python model of the room."""

import itertools
import math
import os
import shutil
import subprocess
from fractions import Fraction

import pytest

from drl import room
from mica2_helpers import run_make

SETTINGS = (1, 2, 3, 4)
SETTINGS_DIR = room.SETTINGS_DIR


# ---- helpers -------------------------------------------------------------

def joint_actions(s):
    """All joint actions in string order (mote 1 the most significant digit)."""
    return [list(levels) for levels in itertools.product(range(room.LEVELS), repeat=s.motes)]


def deviations(s, levels):
    """The joint actions that differ from `levels` in exactly one mote."""
    out = []
    for i in range(s.motes):
        for v in range(room.LEVELS):
            if v != levels[i]:
                other = list(levels)
                other[i] = v
                out.append(other)
    return out


def mixtures(a, b):
    """Joint actions taking each mote's level from a or from b, except a and b."""
    mixes = {tuple(a[i] if pick == 0 else b[i] for i, pick in enumerate(choice))
             for choice in itertools.product((0, 1), repeat=len(a))}
    return [list(m) for m in sorted(mixes - {tuple(a), tuple(b)})]


def mean(values):
    values = list(values)
    return Fraction(sum(values), len(values))


class Table:
    """A setting's global reward for every joint action, by string."""

    def __init__(self, s):
        self.s = s
        self.joints = joint_actions(s)
        self.R = {s.joint_string(j): s.evaluate(j).global_reward for j in self.joints}
        self.best = max(self.R.values())
        self.optima = [k for k in sorted(self.R) if self.R[k] == self.best]
        self.runner_up = max(v for v in self.R.values() if v < self.best)

    def r(self, levels):
        return self.R[self.s.joint_string(levels)]

    def strict_equilibrium(self, levels):
        return all(self.r(d) < self.r(levels) for d in deviations(self.s, levels))

    def deviation_mean(self, levels):
        return mean(self.r(d) for d in deviations(self.s, levels))


_tables = {}


def table(n):
    if n not in _tables:
        _tables[n] = Table(room.load_setting(n))
    return _tables[n]


def levels_of(text):
    return [int(ch) for ch in text]


def connected(s):
    seen, todo = {0}, [0]
    while todo:
        for j in s.neighbours(todo.pop()):
            if j not in seen:
                seen.add(j)
                todo.append(j)
    return len(seen) == s.motes


def reference(s, levels):
    """The spec's room model written out directly: (R, local rewards, counts)."""
    counts = [[0] * s.cols for _ in range(s.rows)]
    lit = []
    for i, (pr, pc) in enumerate(s.positions):
        cells = []
        if levels[i]:
            rad = s.radius[levels[i]]
            cells = [(r, c) for r in range(s.rows) for c in range(s.cols)
                     if abs(r - pr) <= rad and abs(c - pc) <= rad]
        for r, c in cells:
            counts[r][c] += 1
        lit.append(cells)

    def g(n):
        return -s.d if n == 0 else s.u if n == 1 else -s.w

    R = sum(g(n) for row in counts for n in row) - sum(s.cost[v] for v in levels)
    local = [sum(Fraction(g(counts[r][c]), counts[r][c]) for r, c in lit[i]) - s.cost[levels[i]]
             for i in range(s.motes)]
    for r in range(s.rows):
        for c in range(s.cols):
            if counts[r][c] == 0:
                dist = [((r - pr) ** 2 + (c - pc) ** 2, i) for i, (pr, pc) in enumerate(s.positions)]
                local[min(dist)[1]] -= s.d
    return R, local, counts


def write_setting(tmp_path, text, name="s.conf"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


SETTING2_TEXT = open(os.path.join(SETTINGS_DIR, "setting2.conf")).read()


def with_dark(d):
    return SETTING2_TEXT.replace("reward.dark = 0", "reward.dark = %d" % d)


# ---- the model -----------------------------------------------------------

@pytest.mark.parametrize("n", SETTINGS)
def test_setting_files_load(n):
    s = room.load_setting(n)
    assert s.motes == 5 and (s.rows, s.cols) == (10, 10)
    assert s.radius[0] == 0 and s.cost[0] == 0
    assert room.load_setting(str(n)).positions == s.positions
    assert room.load_setting(os.path.join(SETTINGS_DIR, "setting%d.conf" % n)).name == s.name


@pytest.mark.parametrize("n", SETTINGS)
def test_joint_numbering(n):
    s = room.load_setting(n)
    assert s.joint_count() == 243
    for index, levels in enumerate(joint_actions(s)):
        assert s.joint_index(levels) == index
        assert s.joint_levels(index) == levels
        assert s.joint_string(levels) == "".join(map(str, levels))


@pytest.mark.parametrize("n", SETTINGS + ("dark",))
def test_matches_reference_and_local_rewards_sum_to_global(n, tmp_path):
    s = room.load_setting(n) if n != "dark" else room.load_setting(write_setting(tmp_path, with_dark(7)))
    for levels in joint_actions(s):
        out = s.evaluate(levels)
        R, local, counts = reference(s, levels)
        assert sum(out.local) == out.global_reward == R
        assert out.local == local
        assert s.cells(levels) == counts
        flat = [n for row in counts for n in row]
        assert (out.dark, out.lit_once, out.overlit) == (flat.count(0), flat.count(1), 100 - flat.count(0) - flat.count(1))
        assert out.lamp_cost == sum(s.cost[v] for v in levels)
        assert out.state == [min(counts[r][c], 2) for r, c in s.positions]


def test_setting2_by_hand():
    s = room.load_setting(2)
    off = s.evaluate("00000")
    assert off == room.Outcome(0, [0] * 5, [0] * 5, 100, 0, 0, 0)
    # mote 2 at (2, 2), level 1: a 3 x 3 square inside the room
    one = s.evaluate("01000")
    assert one.global_reward == 9 * 60 - 30
    assert one.local == [0, 9 * 60 - 30, 0, 0, 0]
    assert one.state == [0, 1, 0, 0, 0]
    assert sum(map(sum, s.cells("01000"))) == 9
    # the four quadrant lamps at level 2 tile the room
    tiled = s.evaluate("02222")
    assert (tiled.lit_once, tiled.overlit, tiled.dark) == (100, 0, 0)
    assert tiled.global_reward == 100 * 60 - 4 * 915
    # mote 1 at (1, 4) and mote 2 at (2, 2), both at level 1, share 2 cells
    both = s.evaluate("11000")
    assert (both.lit_once, both.overlit) == (14, 2)
    assert both.global_reward == 14 * 60 - 2 * 60 - 2 * 30
    assert both.local == [7 * 60 - 60 - 30] * 2 + [0, 0, 0]
    assert both.state == [1, 1, 0, 0, 0]


def test_dark_cells_go_to_the_nearest_mote_ties_to_the_lower(tmp_path):
    # motes at (0, 0) and (0, 2): column 1 is as near to both, so goes to mote 1
    text = "\n".join(["name = two", "grid = 10 10", "motes = 2", "mote.1 = 0 0", "mote.2 = 0 2",
                      "radius.1 = 1", "radius.2 = 2", "reward.lit_once = 60", "reward.overlit = 60",
                      "reward.dark = 10", "cost.1 = 30", "cost.2 = 90"])
    s = room.load_setting(write_setting(tmp_path, text))
    assert s.evaluate([0, 0]).local == [-10 * 20, -10 * 80]
    # mote 2 at level 2 lights rows 0-2, columns 0-4: 15 cells, 6 of them mote 1's
    out = s.evaluate([0, 2])
    assert out.local == [-10 * 14, 15 * 60 - 90 - 10 * 71]
    assert out.global_reward == 15 * 60 - 85 * 10 - 90


@pytest.mark.parametrize("n", SETTINGS)
def test_optimal_set_and_bounds_match_enumeration(n):
    t = table(n)
    assert t.s.optimal_set() == (t.best, t.optima)
    locals_ = [v for j in t.joints for v in t.s.evaluate(j).local]
    assert t.s.reward_bounds() == (min(locals_), max(locals_), min(t.R.values()), max(t.R.values()))


def test_optimal_set_reports_the_full_count_when_cut_short():
    import ctypes
    s = room.load_setting(2)
    indices = (ctypes.c_uint32 * 1)()
    best = ctypes.c_int32()
    n = room._library().lg_optimal_set(ctypes.byref(s._c), indices, 1, ctypes.byref(best))
    assert (n, best.value, indices[0]) == (2, 2340, s.joint_index("02222"))


def test_bad_joint_actions_are_refused():
    s = room.load_setting(2)
    for bad in ("0222", "022223", "02232", [0, 1, 2, 3, 0], [0] * 4):
        with pytest.raises(ValueError):
            s.evaluate(bad)
    with pytest.raises(ValueError):
        s.joint_levels(243)


@pytest.mark.parametrize("n", SETTINGS)
def test_neighbours_are_the_overlapping_level2_squares(n):
    s = room.load_setting(n)
    reach = 2 * s.radius[2]
    for i in range(s.motes):
        want = [j for j in range(s.motes) if j != i and
                max(abs(s.positions[i][0] - s.positions[j][0]), abs(s.positions[i][1] - s.positions[j][1])) <= reach]
        assert s.neighbours(i) == want
        for j in want:
            assert i in s.neighbours(j)
            # some performed joint action really lights a cell with both
            levels = [0] * s.motes
            levels[i] = levels[j] = 2
            assert s.evaluate(levels).overlit > 0


# ---- the settings' properties (spec, "Settings") -------------------------

def test_setting2_as_given():
    t = table(2)
    assert t.s.positions == [(1, 4), (2, 2), (2, 7), (7, 2), (7, 7)]
    assert t.s.radius == [0, 1, 2] and (t.s.u, t.s.w, t.s.d) == (60, 60, 0) and t.s.cost == [0, 30, 915]
    assert t.optima == ["02222", "11122"]
    assert t.best == 2340
    assert t.runner_up == 2265
    assert [t.s.neighbours(i) for i in range(5)] == [[1, 2], [0], [0], [], []]


def test_setting1_has_exactly_one_optimum():
    assert len(table(1).optima) == 1


@pytest.mark.parametrize("n", (2, 3, 4))
def test_other_settings_have_several_optima(n):
    assert len(table(n).optima) >= 2


@pytest.mark.parametrize("n", (1, 3, 4))
def test_optimum_beats_runner_up_by_two_percent(n):
    t = table(n)
    assert t.best - t.runner_up >= Fraction(2, 100) * abs(t.best)


def test_setting3_is_a_penalty_game():
    t = table(3)
    assert len(t.optima) == 2
    a, b = map(levels_of, t.optima)
    assert sum(x != y for x, y in zip(a, b)) >= 3
    assert t.strict_equilibrium(a) and t.strict_equilibrium(b)
    mixes = mixtures(a, b)
    assert len(mixes) == 2 ** sum(x != y for x, y in zip(a, b)) - 2
    assert mean(t.r(m) for m in mixes) < mean(t.R.values())


def test_setting4_is_a_climbing_game():
    t = table(4)
    safe = [levels for levels in t.joints
            if t.r(levels) < t.best and t.strict_equilibrium(levels)
            and all(t.deviation_mean(levels) > t.deviation_mean(levels_of(o)) for o in t.optima)]
    assert safe
    for levels in safe:
        assert len(deviations(t.s, levels)) == 10


@pytest.mark.parametrize("n", (3, 4))
def test_coordination_graph_connected(n):
    assert connected(room.load_setting(n))


def test_setting_headers_state_their_numbers():
    """Each file's opening comment names R*, the optimal set and the runner-up."""
    for n in SETTINGS:
        t = table(n)
        with open(os.path.join(SETTINGS_DIR, "setting%d.conf" % n)) as f:
            head = "".join(itertools.takewhile(lambda line: line.startswith("#"), f))
        assert "R* = %d" % t.best in head
        assert "runner-up %d" % t.runner_up in head
        for o in t.optima:
            assert o in head


def test_design_tool_describes_the_settings(capsys):
    from drl import design_settings
    assert design_settings.main(["describe", "3", "4"]) == 0
    out = capsys.readouterr().out
    assert "R* = 2880, optimal set {01102, 22220}" in out
    assert "their 30 mixtures average -720.0 (below the mean)" in out
    assert "best 11110 (R = 3480" in out
    assert design_settings.main(["sweep", "2", "cost.2", "900", "930", "15"]) == 0
    assert "cost.2 = 915    R* = 2340   {02222, 11122}" in capsys.readouterr().out


# ---- environments --------------------------------------------------------

@pytest.mark.parametrize("rho", (0.2, 0.5))
@pytest.mark.parametrize("chosen", range(3))
def test_table_t_frequencies(rho, chosen):
    s = room.load_setting(2)
    env = room.Environment(s, "full", rho, seed=1234 + chosen)
    draws = 20000
    seen = [0] * 3
    for _ in range(draws):
        seen[env.perform(3, chosen)] += 1
    for b in range(3):
        p = 1 - rho if b == chosen else rho / 2
        assert abs(seen[b] - draws * p) <= 5 * math.sqrt(draws * p * (1 - p)), (b, seen)


def test_partial_environment_only_touches_listed_motes():
    s = room.load_setting(2)
    assert s.stochastic == [0, 1]
    env = room.Environment(s, "partial", 0.5, seed=9)
    assert env.stochastic == [0, 1]
    slipped = [0] * 5
    for k in range(3000):
        for mote in range(5):
            if env.perform(mote, k % 3) != k % 3:
                slipped[mote] += 1
    assert slipped[0] > 0 and slipped[1] > 0
    assert slipped[2:] == [0, 0, 0]
    det = room.Environment(s, "deterministic", 1.0, seed=9)
    assert all(det.perform(m, a) == a for m in range(5) for a in range(3) for _ in range(50))
    full = room.Environment(s, "full", 1.0, seed=9)
    assert all(full.perform(m, a) != a for m in range(5) for a in range(3) for _ in range(50))


def test_same_seed_same_draws():
    s = room.load_setting(2)

    def run(seed):
        env = room.Environment(s, "full", 0.2, seed)
        return [env.perform(k % 5, k % 3) for k in range(2000)]

    assert run(5) == run(5)
    assert run(5) != run(6)


def test_environment_rejects_unknown_kind():
    with pytest.raises(ValueError, match="unknown environment"):
        room.Environment(room.load_setting(2), "chaotic")


# ---- the loader's errors -------------------------------------------------

def line_of(text, key):
    for number, line in enumerate(text.splitlines(), 1):
        if line.split("=")[0].strip() == key:
            return number
    raise KeyError(key)


def replace(key, value):
    return SETTING2_TEXT.replace(
        next(line for line in SETTING2_TEXT.splitlines() if line.split("=")[0].strip() == key),
        "%s = %s" % (key, value))


BAD = [
    # (what, text, key, value, what the message says)
    ("unknown key", SETTING2_TEXT + "colour = red\n", "colour", "red", "unknown key"),
    ("duplicate key", SETTING2_TEXT + "motes = 5\n", "motes", "5", "duplicate key"),
    ("non-integer weight", replace("reward.lit_once", "60.5"), "reward.lit_once", "60.5", "not an integer"),
    ("non-integer cost", replace("cost.1", "abc"), "cost.1", "abc", "not an integer"),
    ("wrong grid size", replace("grid", "12 12"), "grid", "12 12", "10 x 10"),
    ("mote off the grid", replace("mote.3", "10 4"), "mote.3", "10 4", "off the 10 x 10 grid"),
    ("two motes on a cell", replace("mote.4", "2 2"), "mote.4", "2 2", "same cell as mote.2"),
    ("w not divisible", replace("reward.overlit", "50"), "reward.overlit", "50", "multiple of 60"),
    ("mote beyond motes", SETTING2_TEXT + "mote.6 = 5 5\n", "mote.6", "5 5", "beyond motes = 5"),
    ("too many motes", replace("motes", "9"), "motes", "9", "out of range 1..8"),
    ("radius.2 below radius.1", replace("radius.2", "0"), "radius.2", "0", "smaller than radius.1"),
    ("radius out of range", replace("radius.1", "10"), "radius.1", "10", "out of range"),
    ("negative cost", replace("cost.2", "-5"), "cost.2", "-5", "must not be negative"),
    ("stochastic mote not a mote", replace("stochastic_motes", "1 6"), "stochastic_motes", "1 6", "6 is not a mote"),
]


@pytest.mark.parametrize("what,text,key,value,fragment", BAD, ids=[b[0] for b in BAD])
def test_loader_errors(tmp_path, what, text, key, value, fragment):
    path = write_setting(tmp_path, text)
    lines = [n for n, line in enumerate(text.splitlines(), 1) if line.split("=")[0].strip() == key]
    with pytest.raises(room.SettingError) as info:
        room.load_setting(path)
    message = str(info.value)
    assert message.startswith("%s:%d: %s: '%s': " % (path, lines[-1], key, value)), message
    assert fragment in message
    assert "\n" not in message


def test_loader_missing_key(tmp_path):
    text = SETTING2_TEXT.replace("reward.dark = 0\n", "")
    path = write_setting(tmp_path, text)
    with pytest.raises(room.SettingError) as info:
        room.load_setting(path)
    assert str(info.value) == "%s: missing key 'reward.dark'" % path


def test_loader_missing_file(tmp_path):
    path = str(tmp_path / "nowhere.conf")
    with pytest.raises(room.SettingError, match="nowhere.conf: cannot open"):
        room.load_setting(path)


def test_loader_accepts_any_order_comments_and_crlf(tmp_path):
    lines = [line for line in SETTING2_TEXT.splitlines() if line and not line.startswith("#")]
    text = "\r\n".join(["# reordered", ""] + [line + "   # note" for line in reversed(lines)]) + "\r\n"
    s = room.load_setting(write_setting(tmp_path, text))
    assert s.positions == room.load_setting(2).positions
    assert s.optimal_set() == (2340, ["02222", "11122"])


def test_stochastic_motes_default_and_parse(tmp_path):
    text = "\n".join(line for line in SETTING2_TEXT.splitlines() if not line.startswith("stochastic_motes"))
    assert room.load_setting(write_setting(tmp_path, text)).stochastic == [0, 1]
    assert room.parse_setting(replace("stochastic_motes", "5 3")).stochastic == [2, 4]
    assert room.parse_setting(replace("stochastic_motes", "")).stochastic == []


# ---- the generator -------------------------------------------------------

def generate(*args):
    return subprocess.run([room.GENERATOR] + list(args), capture_output=True, text=True)


def test_generator_setting2(tmp_path):
    src = os.path.join(SETTINGS_DIR, "setting2.conf")
    first, second = tmp_path / "a.h", tmp_path / "b.h"
    assert generate(src, "-o", str(first)).returncode == 0
    assert generate(src, "-o", str(second)).returncode == 0
    text = first.read_text()
    assert text == second.read_text() == generate(src).stdout
    assert "#ifndef LIGHTGRID_SETTING_H" in text and src in text
    assert '#define LG_SETTING_NAME "Setting 2"' in text
    assert "#define LG_SETTING_MOTES 5\n" in text
    assert "#define LG_SETTING_NEIGHBOURS { 0x06, 0x01, 0x01, 0x00, 0x00 }" in text
    assert "#define LG_SETTING_NEIGHBOUR_COUNT { 2, 1, 1, 0, 0 }" in text
    lmin, lmax, gmin, gmax = room.load_setting(2).reward_bounds()
    for name, v in (("LOCAL_REWARD_MIN", lmin), ("LOCAL_REWARD_MAX", lmax),
                    ("GLOBAL_REWARD_MIN", gmin), ("GLOBAL_REWARD_MAX", gmax)):
        assert "#define LG_SETTING_%s %s\n" % (name, "(%d)" % v if v < 0 else v) in text
    # the header is usable C: arrays initialised from it hold the masks
    probe = tmp_path / "probe.c"
    probe.write_text('#include "a.h"\n#include <stdio.h>\n'
                     "static const unsigned char nb[] = LG_SETTING_NEIGHBOURS;\n"
                     "static const unsigned char cnt[] = LG_SETTING_NEIGHBOUR_COUNT;\n"
                     'int main(void) { printf("%d %d %d %d\\n", nb[0], cnt[0], (int)sizeof nb,'
                     " LG_SETTING_GLOBAL_REWARD_MIN); return 0; }\n")
    exe = tmp_path / "probe"
    subprocess.run(["gcc", "-Wall", "-Werror", "-o", str(exe), str(probe)], check=True, cwd=tmp_path)
    assert subprocess.run([str(exe)], capture_output=True, text=True).stdout == "6 2 5 %d\n" % gmin


def test_generator_refuses_a_broken_setting(tmp_path):
    path = write_setting(tmp_path, replace("reward.overlit", "50"))
    out = tmp_path / "out.h"
    done = generate(path, "-o", str(out))
    assert done.returncode == 1
    with pytest.raises(room.SettingError) as info:
        room.load_setting(path)
    assert done.stderr == str(info.value) + "\n"
    assert not out.exists()
    assert generate().returncode == 2


def test_library_compiles_for_avr():
    if not shutil.which("avr-gcc"):
        pytest.skip("avr-gcc not installed")
    done = run_make(["-s", "-C", room.LIB_DIR, "avr-check"])
    assert done.returncode == 0, done.stderr
    assert "warning" not in done.stderr
