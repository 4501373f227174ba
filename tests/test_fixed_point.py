"""lib/drl fixed-point toolkit: FixedPoint.h, Exploration.h, Schedule.h, ExpTable.h.

tests/c/fixed_point_check.c runs the helpers on the host (built here with
UBSan, so an overflow or bad shift fails the run instead of passing quietly);
the tests hold its output against exact integer models written from the
headers' contracts and against double-precision references. The last tests
compile the headers for the mote with avr-gcc.
"""
import math
import os
import random
import re
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
DRL = os.path.join(ROOT, "lib", "drl")
DRIVER = os.path.join(ROOT, "tests", "c", "fixed_point_check.c")

I32_MIN, I32_MAX = -2 ** 31, 2 ** 31 - 1
HOST_FLAGS = ["-std=c99", "-O1", "-Wall", "-Wextra", "-Wconversion", "-pedantic", "-Werror"]
UBSAN = ["-fsanitize=undefined", "-fno-sanitize-recover=all"]


@pytest.fixture(scope="module")
def fpc(tmp_path_factory):
    """Runs the driver: fpc("sub", args..., stdin=...) -> list of output lines' ints."""
    exe = str(tmp_path_factory.mktemp("fixed_point") / "fixed_point_check")
    cmd = ["gcc"] + HOST_FLAGS + UBSAN + ["-I", DRL, DRIVER, "-o", exe]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr

    def run(*args, stdin=None):
        res = subprocess.run([exe] + [str(a) for a in args], input=stdin,
                             capture_output=True, text=True)
        assert res.returncode == 0 and not res.stderr, (args[:4], res.stderr)
        rows = [[int(w) for w in line.split()] for line in res.stdout.splitlines()]
        return [r[0] if len(r) == 1 else r for r in rows]

    return run


# ---- exact models of the contracts (plain integer maths, not the C tricks) ----

def sat16(x):
    return max(-32767, min(32767, x))


def round_shift(x, k):
    """x / 2^k to nearest, ties away from zero."""
    if k == 0:
        return x
    q, r = divmod(abs(x), 1 << k)
    q += 2 * r >= 1 << k
    return q if x >= 0 else -q


def mul_q16(x, g):
    return round_shift(x * g, 16)


def from_int(r, frac):
    return sat16(r << frac) if frac >= 0 else sat16(round_shift(r, -frac))


def q_update(q, r, mn, g, k):
    return sat16(q + round_shift(r + mul_q16(mn, g) - q, k))


def q_update_stochastic(q, r, mn, g, k, u):
    return sat16(q + ((r + mul_q16(mn, g) - q + (u & ((1 << k) - 1))) >> k))


def argmax(v, off):
    n = len(v)
    best = max(v)
    return next((off + i) % n for i in range(n) if v[(off + i) % n] == best)


def exp_table():
    return [math.floor(65535 * math.exp(-i / 16) + 0.5) for i in range(256)]


def boltzmann_index(d, t):
    """The documented index: round(d * inv / 2^24), inv = floor(2^28 / T)."""
    inv = (1 << 28) // t
    return (d * inv + (1 << 23)) >> 24


def boltzmann_weight(d, t, table):
    if d >= 16 * t:
        return 0
    x = boltzmann_index(d, t)
    return table[x] if x < 256 else 0


def decay_step(e, d32):
    return (e * d32 + (1 << 31)) >> 32


def mul_q24(a, e):
    return (a * e + (1 << 23)) >> 24


def stdin_lines(rows):
    return "".join(" ".join(str(x) for x in row) + "\n" for row in rows)


def within(count, n, p, sigmas=5.0, extra=0.0):
    """count/n agrees with p to sigmas standard errors (plus a model error)."""
    sd = math.sqrt(max(p * (1 - p), 1.0 / n) / n)
    return abs(count / n - p) <= sigmas * sd + extra


# ---- saturation ----

def test_sat16_clamps_both_ends_and_keeps_the_sentinel_out(fpc):
    xs = [I32_MIN, -40000, -32769, -32768, -32767, -1, 0, 1, 32767, 32768, 40000, I32_MAX]
    assert fpc("sat16", *xs) == [sat16(x) for x in xs]
    assert -32768 not in fpc("sat16", *xs)


def test_add32_saturates_instead_of_wrapping(fpc):
    pairs = [(I32_MAX, 1), (I32_MAX, I32_MAX), (I32_MIN, -1), (I32_MIN, I32_MIN),
             (I32_MAX, I32_MIN), (I32_MIN, I32_MAX), (5, -7), (0, I32_MIN), (I32_MAX - 3, 3)]
    rnd = random.Random(1)
    pairs += [(rnd.randint(I32_MIN, I32_MAX), rnd.randint(I32_MIN, I32_MAX)) for _ in range(500)]
    got = fpc("add32", *[x for p in pairs for x in p])
    assert got == [max(I32_MIN, min(I32_MAX, a + b)) for a, b in pairs]


def test_updates_that_would_overflow_clamp(fpc):
    rows = [
        (32767, 32767, 32767, 65535, 0),      # target ~ +98000: clamps at +32767
        (32767, 32767, 32767, 65535, 1),
        (-32767, -32767, -32768, 65535, 0),   # target ~ -98000: clamps at -32767, not -32768
        (-32767, -32767, -32767, 65535, 2),
        (30000, 30000, 30000, 58982, 0),
        (-30000, 32767, -32767, 65535, 0),    # large delta of either sign, in range
    ]
    got = fpc("qupd", stdin=stdin_lines(rows))
    assert got == [q_update(*r) for r in rows]
    assert got[:4] == [32767, 32767, -32767, -32767]
    stoch = [r + (65535,) for r in rows[:4]]
    assert fpc("qupd", stdin=stdin_lines(stoch)) == [32767, 32767, -32767, -32767]


def test_from_int_saturates_and_rounds_negative_frac_to_nearest(fpc):
    big = [I32_MIN, -1000000, -513, -512, 511, 512, 1000000, I32_MAX, 0, 1, -1]
    for frac in (0, 6, 10, 15, 16, 31):
        assert fpc("fromint", frac, *big) == [from_int(r, frac) for r in big], frac
    assert fpc("fromint", 6, 511, 512, -512, -513) == [32704, 32767, -32767, -32767]
    # r / 2^-frac to nearest, ties away from zero
    assert fpc("fromint", -1, 5, -5, 4, 3, -3, 1, -1) == [3, -3, 2, 2, -2, 1, -1]
    assert fpc("fromint", -2, 5, 6, 7, -5, -6, -7) == [1, 2, 2, -1, -2, -2]
    assert fpc("fromint", -31, I32_MIN, I32_MAX, 2 ** 30, 2 ** 30 - 1) == [-1, 1, 1, 0]
    assert fpc("fromint", -32, I32_MIN, I32_MAX, 5) == [-1, 0, 0]
    assert fpc("fromint", -40, I32_MIN, I32_MAX) == [0, 0]
    rnd = random.Random(2)
    rs = [rnd.randint(I32_MIN, I32_MAX) for _ in range(300)]
    for frac in (-1, -7, -16, -20):
        assert fpc("fromint", frac, *rs) == [from_int(r, frac) for r in rs], frac


# ---- rounding ----

def test_rshift_round_is_symmetric_to_nearest_ties_away(fpc):
    assert fpc("round", 1, 1, 2, 3, 5, -1, -2, -3, -5) == [1, 1, 2, 3, -1, -1, -2, -3]
    assert fpc("round", 2, 1, 2, 3, 6, -1, -2, -3, -6) == [0, 1, 1, 2, 0, -1, -1, -2]
    assert fpc("round", 0, 7, -7, I32_MIN) == [7, -7, I32_MIN]
    assert fpc("round", 31, I32_MIN, I32_MAX, 2 ** 30, -2 ** 30, 2 ** 30 - 1) == [-1, 1, 1, -1, 0]
    rnd = random.Random(3)
    for k in list(range(0, 32)):
        xs = [rnd.randint(I32_MIN, I32_MAX) for _ in range(40)]
        xs += [rnd.randint(-2 ** 18, 2 ** 18) for _ in range(40)]
        if k:  # exact ties of both signs
            xs += [s * (2 * m + 1) << (k - 1) for m in (0, 1, 5) for s in (1, -1)
                   if (2 * m + 1) << (k - 1) <= I32_MAX]
        xs += [I32_MIN, I32_MAX]
        got = fpc("round", k, *xs)
        assert got == [round_shift(x, k) for x in xs], k
        neg = fpc("round", k, *[-x for x in xs if x != I32_MIN])
        assert neg == [-g for g, x in zip(got, xs) if x != I32_MIN], k


def test_rshift_floor(fpc):
    assert fpc("floor", 1, 1, 3, -1, -2, -3) == [0, 1, -1, -1, -2]
    rnd = random.Random(4)
    for k in range(0, 32):
        xs = [rnd.randint(I32_MIN, I32_MAX) for _ in range(40)] + [I32_MIN, I32_MAX, -1, 0]
        assert fpc("floor", k, *xs) == [x >> k for x in xs], k


def test_mul_q16_rounds_symmetrically_and_floor_never_rounds_up(fpc):
    assert fpc("mulq16", 32768, 1, 3, -1, -3, 2) == [1, 2, -1, -2, 1]     # ties away from 0
    assert fpc("mulq16f", 32768, 1, 3, -1, -3) == [0, 1, -1, -2]
    assert fpc("mulq16f", 65535, 1, 65536, -1, -65536) == [0, 65535, -1, -65535]
    assert fpc("mulq16", 58982, 1000, -1000) == [900, -900]
    rnd = random.Random(5)
    for g in (0, 1, 255, 32768, 58982, 65144, 65535, rnd.randint(0, 65535)):
        xs = [rnd.randint(-2 ** 17, 2 ** 17) for _ in range(100)] + [2 ** 17, -2 ** 17, 0]
        xs += [rnd.randint(I32_MIN, I32_MAX) for _ in range(30)] + [I32_MIN, I32_MAX]
        assert fpc("mulq16", g, *xs) == [mul_q16(x, g) for x in xs], g
        assert fpc("mulq16f", g, *xs) == [(x * g) >> 16 for x in xs], g


# ---- Q-learning update ----

def test_q_update_matches_exact_model_on_random_inputs(fpc):
    rnd = random.Random(6)
    rows = []
    for _ in range(3000):
        rows.append((rnd.randint(-32767, 32767), rnd.randint(-32767, 32767),
                     rnd.choice([rnd.randint(-32768, 32767), rnd.randint(-300, 300)]),
                     rnd.choice([0, 32768, 58982, 65535, rnd.randint(0, 65535)]),
                     rnd.randint(0, 16)))
    assert fpc("qupd", stdin=stdin_lines(rows)) == [q_update(*r) for r in rows]
    stoch = [r + (rnd.randint(0, 65535),) for r in rows]
    assert fpc("qupd", stdin=stdin_lines(stoch)) == [q_update_stochastic(*r) for r in stoch]


def q_sequence(seed, states, actions, steps, rewards):
    """A fixed random walk on a small MDP: (s, a, r, s2) with integer rewards."""
    rnd = random.Random(seed)
    mean = [[rnd.choice(rewards) for _ in range(actions)] for _ in range(states)]
    nxt = [[rnd.randrange(states) for _ in range(actions)] for _ in range(states)]
    s, seq = 0, []
    for _ in range(steps):
        a = rnd.randrange(actions)
        # rewards are noisy, transitions mostly fixed, so values keep moving
        r = mean[s][a] if rnd.random() < 0.7 else rnd.choice(rewards)
        s2 = nxt[s][a] if rnd.random() < 0.8 else rnd.randrange(states)
        seq.append((s, a, r, s2))
        s = s2
    return seq


@pytest.mark.parametrize("gamma16,alpha_shift,frac,rewards", [
    (58982, 3, 6, list(range(-30, 12))),  # climbing-game rewards as an MDP: Q9.6 (section 1.1)
    (32768, 1, 9, list(range(-30, 12))),  # Qbound 60: F = 9
    (0, 4, 10, [-30, -7, 0, 5, 6, 11]),   # repeated game, gamma = 0
])
def test_q_sequence_tracks_double_precision(fpc, gamma16, alpha_shift, frac, rewards):
    states, actions, steps = 4, 3, 4000
    # F from algorithms.md 1.1, so nothing saturates (the real-valued reference would not)
    assert 30 / (1 - gamma16 / 65536) * 2 ** frac <= 32767
    seq = q_sequence(7 + alpha_shift, states, actions, steps, rewards)
    got = fpc("qseq", states, actions, gamma16, alpha_shift, frac, stdin=stdin_lines(seq))
    assert len(got) == steps

    # 1. bit-exact against the integer model
    qi = [[0] * actions for _ in range(states)]
    exact = []
    for s, a, r, s2 in seq:
        qi[s][a] = q_update(qi[s][a], from_int(r, frac), max(qi[s2]), gamma16, alpha_shift)
        exact.append(qi[s][a])
    assert got == exact

    # 2. against real arithmetic. Error e = Q_fix - 2^F Q_real of the updated
    # entry: e' = (1 - alpha) e + alpha gamma (max error of s2) + alpha eps_g + eps_a,
    # with |eps_g| <= 1/2 (rounding gamma * max_next) and |eps_a| <= 1/2 (the
    # alpha shift). By induction every entry stays within
    #     E = (1 + alpha) / (2 alpha (1 - gamma))  LSB.
    # That worst case has every rounding going the same way, which is what a
    # truncating alpha step does (it costs 1/2 LSB per update on average and
    # settles near -E), so the bound alone would let it through; the mean error
    # over the run does not (E/4; rounding to nearest gives well under that).
    # A wrong gamma (e.g. Q0.8's 0.8984 for 0.9) moves the fixed point, which
    # shows in the mean as well (-21 LSB in the first case). Smaller slips,
    # such as truncating gamma * max_next, hide in this envelope and are left
    # to the bit-exact comparison above.
    alpha, gamma = 2.0 ** -alpha_shift, gamma16 / 65536.0
    bound = (1 + alpha) / (2 * alpha * (1 - gamma))
    qd = [[0.0] * actions for _ in range(states)]
    errors = []
    for (s, a, r, s2), qf in zip(seq, got):
        qd[s][a] += alpha * (r + gamma * max(qd[s2]) - qd[s][a])
        errors.append(qf - qd[s][a] * 2 ** frac)
    worst = max(abs(e) for e in errors)
    assert worst <= bound, (worst, bound)
    late = errors[steps // 4:]
    mean = sum(late) / len(late)
    assert abs(mean) <= bound / 4, (mean, bound)


def test_stochastic_rounding_has_no_dead_zone(fpc):
    k = 4
    # Over all 2^k values of the random bits the step is exactly delta / 2^k on
    # average, while round-to-nearest gives 0 for |delta| < 2^(k-1).
    q = 100
    deltas = list(range(-40, 41))
    rows = [(q, q + d, 0, 0, k, u) for d in deltas for u in range(1 << k)]
    got = fpc("qupd", stdin=stdin_lines(rows))
    det = fpc("qupd", stdin=stdin_lines([(q, q + d, 0, 0, k) for d in deltas]))
    for i, d in enumerate(deltas):
        steps = [g - q for g in got[i << k:(i + 1) << k]]
        assert sum(steps) == d, d                  # mean step = d / 16 exactly
        assert max(steps) - min(steps) <= 1, d     # a dither of one LSB, no more
        assert (det[i] == q) == (abs(d) < 1 << (k - 1)), d

    # Driven towards a fixed target 5 LSB away, the rounded update never moves;
    # the stochastic one gets there and hovers around it.
    for q0, target in ((0, 5), (0, -5), (1000, 1003), (-20, -13)):
        qd, mean1000 = fpc("qconv", q0, target, k, 20000, 11)
        assert qd == q0
        assert abs(mean1000 / 1000 - target) < 0.5, (q0, target, mean1000)


# ---- argmax / max / epsilon-greedy ----

def test_argmax_rotates_ties_by_offset(fpc):
    v = [7, 3, 7, 7, 1]
    expect = {0: 0, 1: 2, 2: 2, 3: 3, 4: 0}
    for off in range(12):
        assert fpc("argmax", off, *v)[0] == expect[off % 5], off
    assert fpc("argmax", 200, 5) == [0]
    assert fpc("argmax", 3, -32768, -32768) == [1]
    rnd = random.Random(8)
    for _ in range(60):
        n = rnd.randint(1, 8)
        vals = [rnd.choice([-32768, -5, 0, 3, 32767]) for _ in range(n)]
        off = rnd.randint(0, 255)
        assert fpc("argmax", off, *vals) == [argmax(vals, off)], (vals, off)
        assert fpc("max", *vals) == [max(vals)]


def test_epsilon_greedy_frequencies(fpc):
    n_samples = 100000
    q = [1, 5, 3, 2]
    for eps16 in (0, 6554, 16384, 65535):
        counts = fpc("eps", eps16, 0, n_samples, 21 + eps16, *q)
        eps = eps16 / 65536.0
        for a, c in enumerate(counts):
            p = eps / len(q) + (1 - eps) * (a == 1)
            assert within(c, n_samples, p), (eps16, counts)
    # ties: exploitation goes to the first tied maximum at or after the offset
    for off, greedy in ((0, 0), (1, 2), (3, 0)):
        counts = fpc("eps", 16384, off, n_samples, 5, 9, 0, 9)
        for a, c in enumerate(counts):
            p = 0.25 / 3 + 0.75 * (a == greedy)
            assert within(c, n_samples, p), (off, counts)


# ---- Boltzmann ----

def test_exp_table_is_round_65535_exp(fpc):
    table = fpc("table")
    assert len(table) == 256 and table[0] == 65535
    assert table == exp_table()
    for i, w in enumerate(table):
        assert abs(w - 65535 * math.exp(-i / 16)) <= 0.5 + 1e-9
    assert all(a >= b for a, b in zip(table, table[1:]))


def test_exp_table_header_is_what_the_generator_writes(tmp_path):
    out = tmp_path / "ExpTable.h"
    subprocess.run([sys.executable, os.path.join(DRL, "gen_exp_table.py"), "-o", str(out)],
                   check=True)
    with open(os.path.join(DRL, "ExpTable.h"), "rb") as f:
        assert out.read_bytes() == f.read()
    assert b"GENERATED" in out.read_bytes() and b"gen_exp_table.py" in out.read_bytes()


@pytest.mark.parametrize("t", [1, 3, 16, 100, 4095, 4096, 65536, 2 ** 24])
def test_boltzmann_weight_for_every_difference(fpc, t):
    table = exp_table()
    got = fpc("bsweep", t)
    assert len(got) == 65536 and got[0] == 65535
    assert got == [boltzmann_weight(d, t, table) for d in range(65536)]
    # and against exp(): the index is within 1/2 + 1/256 of 16 d / T, so each
    # weight is within a factor e^(+-(1/2 + 1/256) / 16) of 65535 e^(-d/T), plus
    # the table's 1/2 LSB; past d / T = 16 the weight is 0 (true value < 0.01).
    slack = math.exp((0.5 + 1 / 256) / 16) - 1
    for d in range(0, 65536, 7):
        w_true = 65535 * math.exp(-d / t)
        assert abs(got[d] - w_true) <= w_true * slack + 0.5, (d, got[d], w_true)
    assert all(a >= b for a, b in zip(got, got[1:]))


def test_boltzmann_temperature_is_clamped(fpc):
    assert fpc("bweights", 0, 5, 4)[:3] == [1, 2 ** 28, 16]
    assert fpc("bweights", 2 ** 24 + 5, 5, 4)[:3] == [2 ** 24, 16, 2 ** 28]
    assert fpc("bweights", 2 ** 32 - 1, 32767, -32768)[3:] == [65535, 65535, 131070]


def test_boltzmann_greedy_weight_and_huge_differences(fpc):
    rnd = random.Random(9)
    for _ in range(40):
        t = rnd.choice([1, 2, 64, 1000, 30000, 2 ** 20])
        v = [rnd.randint(-32768, 32767) for _ in range(rnd.randint(1, 8))]
        out = fpc("bweights", t, *v)
        w, total = out[3:-1], out[-1]
        assert all(wa == 65535 for wa, va in zip(w, v) if va == max(v))
        assert total == sum(w) >= 65535
    # extreme spreads: weight 0, no overflow, and the sampler never picks them
    out = fpc("bweights", 1, 32767, -32767, -32768, 32767)
    assert out[3:] == [65535, 0, 0, 65535, 131070]
    out = fpc("bweights", 4095, 32767, -32768, -32752)
    assert out[3:] == [65535, 0, 0, 65535]
    assert fpc("boltz", 1, 2000, 3, 32767, -32768, -32767) == [2000, 0, 0]
    assert fpc("boltz", 64, 2000, 3, 0, -1025, -20000) == [2000, 0, 0]


def softmax(vals, t):
    m = max(vals)
    w = [math.exp((v - m) / t) for v in vals]
    return [x / sum(w) for x in w]


@pytest.mark.parametrize("t,vals,on_grid", [
    (64, [0, -16, -32, -64], True),                # F = 6, T = 1.0: d/T on the 1/16 grid
    (16, [40, 40, 36, 30, 22], True),              # ties at the top
    (1024, [0, 512, -1024, 3072, 1536, -4096, 3072, 2048], True),  # n = 8
    (640, [100, 50, 0, -100], False),              # off the grid: index rounding shows
    (37, [-3, 10, 25, -40, 0], False),
])
def test_boltzmann_frequencies_match_softmax(fpc, t, vals, on_grid):
    n_samples = 200000
    counts = fpc("boltz", t, n_samples, 31 + t, *vals)
    assert sum(counts) == n_samples
    out = fpc("bweights", t, *vals)
    w, total = out[3:-1], out[-1]
    exact = softmax(vals, t)
    for a, c in enumerate(counts):
        # the sampler draws w_a / W (up to the 1/65536 resolution of rand16)
        assert within(c, n_samples, w[a] / total, extra=1.5 / 65536), (a, counts, w)
        # the weights differ from exp() by the table's rounding (<= 1/2 LSB of
        # 65535) and, off the grid, by the index rounding: a factor e^(+-1/32)
        # on each weight, at most about 2 * 1/32 on a probability.
        model = 2.0 / 65535 + (0.0 if on_grid else exact[a] * (math.exp(2 * (0.5 + 1 / 256) / 16) - 1))
        assert within(c, n_samples, exact[a], extra=model + 1.5 / 65536), (a, counts, exact)


def test_sample_weighted_boundaries(fpc):
    # total 4: u = rand * 4 >> 16, so rand < 16384 gives u = 0 (action 0),
    # the rest u in 1 .. 3 (action 2, since action 1 has weight 0)
    assert [fpc("sample", r, 1, 0, 3)[0] for r in (0, 16383, 16384, 65535)] == [0, 0, 2, 2]
    assert fpc("sample", 123, 0, 0, 0)[0] == 2
    assert [fpc("sample", r, 1, 65535)[0] for r in (0, 1)] == [0, 1]
    # W > 2^16: u reaches W - W / 2^16 at most (rand16's resolution)
    assert fpc("sample", 65535, *([65535] * 7 + [0]))[0] == 6
    assert [fpc("sample", r, *([65535] * 8))[0] for r in (8191, 8192, 65535)] == [0, 1, 7]


# ---- decay schedules ----

@pytest.mark.parametrize("s", [0.006, 1e-4])
def test_decay_follows_exp_and_does_not_stall(fpc, s):
    steps = 60000
    d16 = math.floor(65536 * math.exp(-s) + 0.5)
    d32 = math.floor(2 ** 32 * math.exp(-s) + 0.5)
    for width, d, factor in ((16, d16, d16 << 16), (32, d32, d32)):
        es = [e for _, e in fpc("decay", width, d, steps, 1)]
        assert len(es) == steps + 1 and es[0] == 1 << 24
        # bit-exact: e <- round(e * f) with f in Q0.32 (d16 is f = d16 * 2^16)
        e, model = 1 << 24, [1 << 24]
        for _ in range(steps):
            e = decay_step(e, factor)
            model.append(e)
        assert es == model, width
    # es is now the Q0.32 run (drl_decay_init32).
    # With the Q0.32 factor the factor follows exp(-s t). Each step's rounding
    # is at most 1/2 LSB, so the relative error is at most
    # sum_t 1/2 / e_t ~ (e^(s t) - 1) / (2^25 s): 12 % at t = 60000 for s = 1e-4,
    # reached only if every rounding went the same way (which is what
    # truncation does). Round-to-nearest errors mostly cancel, so 1 % holds
    # and a truncating step fails it.
    for t, e in enumerate(es):
        ref = 2 ** 24 * math.exp(-s * t)
        if ref >= 2 ** 12:
            assert abs(e - ref) <= 0.01 * ref, (t, e, ref)
        assert abs(e - ref) <= 2 ** 8, (t, e, ref)   # 2^-16 absolute, everywhere
    # Not stalled: strictly decreasing as long as a step is worth 1/2 LSB,
    # e * (1 - f) >= 1/2, and stuck below that level only.
    stall = 0.5 / (1 - d32 / 2 ** 32)
    for a, b in zip(es, es[1:]):
        assert b <= a
        assert b < a or a < stall + 1, (a, b)
    if s == 1e-4:
        assert es[-1] < es[-2] and es[-1] > stall


def test_decay_with_a_q16_factor_inherits_its_rate_error(fpc):
    # The reason for init32: d16 = 65529 is e^-1.0682e-4, not e^-1e-4, so after
    # 60000 steps a Q0.16 factor is 33 % low, while d32 is within 1 %.
    s = 1e-4
    d16 = math.floor(65536 * math.exp(-s) + 0.5)
    d32 = math.floor(2 ** 32 * math.exp(-s) + 0.5)
    ref = 2 ** 24 * math.exp(-s * 60000)
    e16 = fpc("decay", 16, d16, 60000, 60000)[-1][1]
    e32 = fpc("decay", 32, d32, 60000, 60000)[-1][1]
    assert e16 < 0.7 * ref and abs(e32 - ref) < 0.01 * ref


def test_decay_value_and_mul_q24(fpc):
    rnd = random.Random(12)
    pairs = [(2 ** 24, 2 ** 24), (2 ** 24, 0), (0, 2 ** 24), (1, 2 ** 23), (3, 2 ** 23), (2 ** 24 - 1, 1)]
    pairs += [(rnd.randint(0, 2 ** 24), rnd.randint(0, 2 ** 24)) for _ in range(400)]
    assert fpc("mulq24", *[x for p in pairs for x in p]) == [mul_q24(a, e) for a, e in pairs]
    # falling (a temperature) and rising schedules, against the exact formula
    for start, floor_value in ((500 << 10, 1 << 10), (2 ** 24, 0), (0, 65535), (6554, 655)):
        rows = fpc("decay", 16, 65144, 3000, 37, start, floor_value)
        for _, e, value in rows:
            if start >= floor_value:
                assert value == floor_value + mul_q24(start - floor_value, e)
            else:
                assert value == floor_value - mul_q24(floor_value - start, e)
        assert rows[0][2] == start


def test_fmq_temperature(fpc):
    # T(x) = e^(-0.006 x) * 499 + 1 with F = 10 (algorithms.md 1.5, 6.1)
    temps = fpc("fmqtemp", 65144, 499, 10, 5000)
    assert temps[0] == 500 * 1024
    for x, t in enumerate(temps):
        ref = (499 * math.exp(-0.006 * x) + 1) * 1024
        assert abs(t - ref) <= 0.003 * ref + 1, (x, t, ref)
        assert t >= 1024
    assert abs(temps[1500] / 1024 - 1.06) < 0.005
    assert temps[-1] - 1024 <= 3   # settles a hair above T = 1 (see drl_decay_step)
    assert fpc("fmqtemp", 65144, 511, 15, 0) == [2 ** 24]   # the documented limit


# ---- the mote ----

AVR_PROBE = r"""
#include "FixedPoint.h"
#include "Exploration.h"
#include "Schedule.h"

volatile int32_t sink32;
volatile uint8_t sink8;
int16_t q[4] = {1, 5, 3, 2};
uint16_t w[4];
drl_boltzmann_t b;
drl_decay_t dc;

void probe(int32_t x, uint8_t k, uint16_t r)
{
  sink32 = fix_sat16(x) + fix_add32_sat(x, 7) + fix_rshift_round(x, k) + fix_rshift_floor(x, k);
  sink32 = fix_mul_q16(x, r) + fix_mul_q16_floor(x, r) + fix_from_int(x, (int8_t)k);
  q[0] = fix_q_update(q[0], q[1], fix_max(q, 4), 58982u, k);
  q[1] = fix_q_update_stochastic(q[1], q[2], q[3], 58982u, k, r);
  sink8 = fix_argmax(q, 4, k);
  sink8 = drl_epsilon_greedy(q, 4, 6554u, r, (uint16_t)x, k);
  drl_decay_init(&dc, 65144u);
  drl_decay_init32(&dc, 4269274647ul);
  drl_decay_step(&dc);
  sink32 = (int32_t)drl_decay_value(&dc, 65535ul, 655ul);
  drl_boltzmann_set_temperature(&b, drl_fmq_temperature(&dc, 499u, 6));
  sink32 = (int32_t)drl_boltzmann_weights(&b, q, 4, w);
  sink8 = drl_boltzmann_pick(&b, q, 4, r);
  sink8 = drl_sample_weighted(w, 4, r);
  sink32 = drl_exp_neg(k) + drl_uniform_index(r, 3);
}
"""


def test_headers_compile_for_the_mote(tmp_path):
    avr_gcc = shutil.which("avr-gcc")
    assert avr_gcc, "avr-gcc is required (make deps installs gcc-avr)"
    src = tmp_path / "probe.c"
    src.write_text(AVR_PROBE)
    obj = tmp_path / "probe.o"
    res = subprocess.run([avr_gcc, "-mmcu=atmega128", "-Os", "-std=c99", "-Wall", "-Wextra",
                          "-Wconversion", "-Werror", "-I", DRL, "-c", str(src), "-o", str(obj)],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    nm = shutil.which("avr-nm") or "avr-nm"
    undefined = subprocess.run([nm, "-u", str(obj)], capture_output=True, text=True,
                               check=True).stdout.split()
    helpers = [u for u in undefined if u.startswith("__") and u != "U"]
    # no float (..sf../..df..) and no 64-bit (..di..) helpers on the mote
    assert not [h for h in helpers if "sf" in h or "df" in h or re.search(r"di\d$", h)], helpers
    # the table is in flash, not copied to RAM
    syms = subprocess.run([shutil.which("avr-objdump") or "avr-objdump", "-t", str(obj)],
                          capture_output=True, text=True, check=True).stdout
    line = next(ln for ln in syms.splitlines() if ln.endswith(" DRL_EXP_NEG"))
    assert ".progmem" in line, line


def test_headers_compile_as_plain_c99_on_the_host(tmp_path):
    from conftest import compile_host_c99
    res = compile_host_c99(tmp_path, AVR_PROBE, DRL)
    assert res.returncode == 0, res.stderr
