"""Structure of light-grid settings, by enumerating every joint action.

    python -m drl.design_settings describe 1 2 lib/lightgrid/settings/setting3.conf
    python -m drl.design_settings sweep 4 cost.2 600 800 50

`describe` prints what the spec asks of a setting: R*, the optimal set, the
runner-up and its margin, the penalty-game facts (two optima, how far apart,
strict equilibria, the mean of their mote-by-mote mixtures against the mean of
all joint actions), the climbing-game facts (non-optimal strict equilibria
whose single-mote deviations average more than those of every optimum) and the
coordination graph. `sweep` changes one key of a setting over a range and
prints a line per value, which is how the settings' weights were chosen (run
from tools/, or with tools/ on PYTHONPATH).
"""

import argparse
import itertools
import sys

from . import room


class Structure:
    def __init__(self, s):
        self.s = s
        self.joints = [list(j) for j in itertools.product(range(room.LEVELS), repeat=s.motes)]
        self.R = {s.joint_string(j): s.evaluate(j).global_reward for j in self.joints}
        self.best = max(self.R.values())
        self.optima = sorted(k for k, v in self.R.items() if v == self.best)
        lower = [v for v in self.R.values() if v < self.best]
        self.runner_up = max(lower) if lower else None
        self.mean = sum(self.R.values()) / len(self.R)

    def deviations(self, key):
        out = []
        for i, ch in enumerate(key):
            for v in range(room.LEVELS):
                if str(v) != ch:
                    out.append(key[:i] + str(v) + key[i + 1:])
        return out

    def strict(self, key):
        return all(self.R[d] < self.R[key] for d in self.deviations(key))

    def deviation_mean(self, key):
        devs = self.deviations(key)
        return sum(self.R[d] for d in devs) / len(devs)

    def margin(self):
        if self.runner_up is None or self.best == 0:
            return None
        return (self.best - self.runner_up) / abs(self.best)

    def mixtures(self, a, b):
        mixes = {"".join(x if pick == 0 else y for x, y, pick in zip(a, b, choice))
                 for choice in itertools.product((0, 1), repeat=len(a))}
        return sorted(mixes - {a, b})

    def penalty(self):
        """(differing motes, both strict, mixture mean) when there are exactly two optima."""
        if len(self.optima) != 2:
            return None
        a, b = self.optima
        mixes = self.mixtures(a, b)
        mix_mean = sum(self.R[m] for m in mixes) / len(mixes) if mixes else None
        return sum(x != y for x, y in zip(a, b)), self.strict(a) and self.strict(b), len(mixes), mix_mean

    def climbing(self):
        """Safe choices, best first: (joint action, R, deviation mean); and the optima's best deviation mean."""
        top = max(self.deviation_mean(o) for o in self.optima)
        safe = [(k, v, self.deviation_mean(k)) for k, v in self.R.items()
                if v < self.best and self.strict(k) and self.deviation_mean(k) > top]
        return sorted(safe, key=lambda x: -x[2]), top

    def edges(self):
        return [(i + 1, j + 1) for i in range(self.s.motes) for j in self.s.neighbours(i) if j > i]

    def connected(self):
        seen, todo = {0}, [0]
        while todo:
            for j in self.s.neighbours(todo.pop()):
                if j not in seen:
                    seen.add(j)
                    todo.append(j)
        return len(seen) == self.s.motes


def describe(s):
    t = Structure(s)
    lines = ["%s (%s)" % (s.name, s.path)]
    head = "  R* = %d, optimal set {%s}" % (t.best, ", ".join(t.optima))
    if t.runner_up is not None:
        ups = sorted(k for k, v in t.R.items() if v == t.runner_up)
        head += "; runner-up %d (%s), %.1f%% below" % (t.runner_up, ", ".join(ups), 100 * t.margin())
    lines.append(head)
    lines.append("  mean over all %d joint actions: %.1f" % (len(t.R), t.mean))
    pen = t.penalty()
    if pen:
        differ, strict, count, mix_mean = pen
        lines.append("  penalty: the optima differ in %d motes; both strict equilibria: %s; "
                     "their %d mixtures average %s (%s the mean)"
                     % (differ, "yes" if strict else "no", count,
                        "-" if mix_mean is None else "%.1f" % mix_mean,
                        "below" if mix_mean is not None and mix_mean < t.mean else "not below"))
    safe, top = t.climbing()
    if safe:
        k, v, dm = safe[0]
        lines.append("  climbing: %d safe choice(s), best %s (R = %d, deviations average %.1f; "
                     "the optima's at most %.1f)" % (len(safe), k, v, dm, top))
    else:
        lines.append("  climbing: no safe choice (the optima's deviations average up to %.1f)" % top)
    edges = t.edges()
    lines.append("  coordination graph: %s (%s)" % (", ".join("%d-%d" % e for e in edges) or "no links",
                                                  "connected" if t.connected() else "not connected"))
    return "\n".join(lines)


def sweep_line(s, key, value):
    t = Structure(s)
    flags = []
    if len(t.optima) == 1:
        flags.append("unique")
    pen = t.penalty()
    if pen and pen[0] >= 3 and pen[1] and pen[3] is not None and pen[3] < t.mean:
        flags.append("penalty")
    if t.climbing()[0]:
        flags.append("climbing")
    margin = t.margin()
    return "%s = %-6s R* = %-6d {%s} runner-up %s margin %s %s" % (
        key, value, t.best, ", ".join(t.optima), t.runner_up,
        "-" if margin is None else "%.1f%%" % (100 * margin), " ".join(flags))


def with_value(text, key, value):
    out, found = [], False
    for line in text.splitlines():
        if line.split("#")[0].split("=")[0].strip() == key:
            line, found = "%s = %s" % (key, value), True
        out.append(line)
    if not found:
        out.append("%s = %s" % (key, value))
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="design_settings", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    d = sub.add_parser("describe", help="the structure of settings (numbers or paths)")
    d.add_argument("settings", nargs="+")
    w = sub.add_parser("sweep", help="one key of a setting over a range of integers")
    w.add_argument("setting")
    w.add_argument("key")
    w.add_argument("start", type=int)
    w.add_argument("stop", type=int, help="inclusive")
    w.add_argument("step", type=int, nargs="?", default=1)
    args = ap.parse_args(argv)
    try:
        if args.command == "describe":
            print("\n".join(describe(room.load_setting(x)) for x in args.settings))
        else:
            path = room.setting_path(args.setting)
            with open(path) as f:
                text = f.read()
            for value in range(args.start, args.stop + 1, max(1, args.step)):
                s = room.parse_setting(with_value(text, args.key, value), path)
                print(sweep_line(s, args.key, value))
    except (room.SettingError, OSError) as e:
        print("design_settings: %s" % e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
