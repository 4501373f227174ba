"""Tables and plots of light-grid runs. From the summaries `lightgrid run`
wrote (lightgrid report): per learner and setting, the share of runs
converged and the median convergence iteration, messages per iteration,
energy, and the RAM its tables take on a mote. From the per-run table
runs.parquet (lightgrid report --to DIR, write_report): every figure and
table the thesis reports, with confidence intervals and sample sizes."""

import glob
import io
import json
import math
import os
import re
import subprocess

from . import chip, experiment, learners, memory, paths, simrun, testbed


SUMMARY_KEYS = ("algorithm", "setting", "environment", "runs", "iterations", "converged_fraction")


def load_summaries(out_dir):
    check_results_dir(out_dir)
    summaries = []
    for path in sorted(glob.glob(os.path.join(glob.escape(out_dir), "summary-*.json"))):
        try:
            with open(path) as f:
                s = json.load(f)
        except (OSError, ValueError) as e:
            raise ReportError("summary %s is not readable JSON (%s)" % (path, _first_line(e)))
        missing = [k for k in SUMMARY_KEYS if not isinstance(s, dict) or k not in s]
        if missing:
            raise ReportError("summary %s has no %s: not a summary `lightgrid run` wrote"
                              % (path, ", ".join(missing)))
        summaries.append(s)
    if not summaries:
        raise experiment.ExperimentError("no summary files (summary-*.json) in %s: run `lightgrid run` first"
                                         % out_dir)
    return summaries


def mica2_sizes(algorithm, setting):
    """(ROM, RAM) bytes of the learner's Mica2 mote image for the setting
    (make mica2, avr-size), NaNs when it does not run on a Mica2 (the
    centralized learner, a matrix game)."""
    path = experiment.setting_file(setting)
    if not learners.get(algorithm).mica2 or path.endswith(".game"):
        return (math.nan, math.nan)
    image = testbed.make_mica2(experiment.APP_DIR, ["DRL=%s" % algorithm,
                                                     "SETTING=%s" % experiment.make_setting(path)])
    return chip.image_sizes(image)


def _key(s):
    a = s["algorithm"]
    return (s["environment"], s.get("rho") or 0, str(s["setting"]), learners.rank(a))


def rows(summaries):
    out = []
    for s in sorted(summaries, key=_key):
        ram = memory.learner_ram(experiment.build(s["algorithm"], s["setting"]))
        out.append({
            "algorithm": s["algorithm"], "setting": s["setting"], "environment": s["environment"],
            "rho": s.get("rho"), "channel": s["channel"], "runs": s["runs"], "iterations": s["iterations"],
            "converged_percent": 100.0 * s["converged_fraction"],
            "median_convergence_iteration": s["median_convergence_iteration"],
            "messages_per_iteration": s["messages_per_iteration"],
            "energy_joules_total": s["energy_joules_total"],
            "mean_global_reward": s["mean_global_reward"],
            "table_ram_bytes": ram["tables"], "learner_ram_bytes": ram["total"],
        })
    return out


COLUMNS = [("algorithm", "learner", "%s"), ("setting", "setting", "%s"), ("runs", "runs", "%d"),
           ("converged_percent", "converged %", "%.1f"),
           ("median_convergence_iteration", "median convergence iteration", "%.0f"),
           ("messages_per_iteration", "messages / iteration", "%.2f"),
           ("mean_global_reward", "mean global reward", "%.1f"),
           ("energy_joules_total", "energy J (5 motes)", "%.1f"),
           ("table_ram_bytes", "table RAM B", "%d"), ("learner_ram_bytes", "learner RAM B", "%d")]


def _cell(fmt, v):
    return "-" if v is None else fmt % v


def markdown(table, out):
    envs = []
    for r in table:
        env = (r["environment"], r["rho"], r["channel"], r["iterations"])
        if env not in envs:
            envs.append(env)
    for env in envs:
        name, rho, channel, iterations = env
        out.write("%s environment%s, %s channel, %d iterations\n\n" % (
            name, " (rho %g)" % rho if rho is not None else "", channel, iterations))
        out.write("| " + " | ".join(c[1] for c in COLUMNS) + " |\n")
        out.write("|" + " --- |" * len(COLUMNS) + "\n")
        for r in table:
            if (r["environment"], r["rho"], r["channel"], r["iterations"]) == env:
                out.write("| " + " | ".join(_cell(c[2], r[c[0]]) for c in COLUMNS) + " |\n")
        out.write("\n")


def csv(table, out):
    keys = list(table[0])
    out.write(",".join(keys) + "\n")
    for r in table:
        out.write(",".join("" if r[k] is None else str(r[k]) for k in keys) + "\n")


def energy_markdown(summaries, out):
    """The motes' energy over each run, split into CPU, radio and LEDs: a row
    per learner, a column per setting, a table per environment."""
    cases = {}
    for s in summaries:
        env = (s["environment"], s.get("rho"), s["channel"], s["iterations"])
        cases.setdefault(env, {})[(s["algorithm"], str(s["setting"]))] = s
    for (name, rho, channel, iterations), by in cases.items():
        settings = sorted({k[1] for k in by}, key=lambda x: (not x.isdigit(), int(x) if x.isdigit() else 0, x))
        algorithms = sorted({k[0] for k in by}, key=learners.rank)
        out.write("%s environment%s, %s channel, %d iterations: joules of all motes, total (CPU + radio + "
                  "LEDs), the mean of the runs\n\n" % (name, " (rho %g)" % rho if rho is not None else "",
                                                        channel, iterations))
        out.write("| learner | " + " | ".join("setting %s" % x for x in settings) + " |\n")
        out.write("|" + " --- |" * (len(settings) + 1) + "\n")
        for a in algorithms:
            cells = []
            for x in settings:
                s = by.get((a, x))
                if s is None:
                    cells.append("")
                    continue
                p = s["energy_joules_parts"]
                if s["energy_joules_total"] is None:
                    cells.append("CPU unknown + %.0f + %.0f" % (p["radio"], p["led"]))
                else:
                    cells.append("%.0f (%.0f + %.0f + %.0f)" % (s["energy_joules_total"], p["cpu"], p["radio"],
                                                               p["led"]))
            out.write("| %s | %s |\n" % (a, " | ".join(cells)))
        out.write("\n")


def convergence_plot(summaries, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    settings = sorted({str(s["setting"]) for s in summaries})
    one_environment = len({(s["environment"], s.get("rho")) for s in summaries}) == 1
    fig, axes = plt.subplots(1, len(settings), figsize=(4.5 * len(settings), 3.6), squeeze=False)
    for ax, setting in zip(axes[0], settings):
        mine = [s for s in sorted(summaries, key=_key) if str(s["setting"]) == setting]
        for s in mine:
            xs = [0] + [p[0] for p in s["convergence_curve"]]
            ys = [0] + [100 * p[1] for p in s["convergence_curve"]]
            ax.plot(xs, ys, label=s["algorithm"] if one_environment else "%s (%s)" % (s["algorithm"], s["environment"]))
        ax.set_title(mine[0]["setting_name"], fontsize=10)
        ax.set_xlabel("iteration")
        ax.set_ylabel("runs converged (%)")
        ax.set_ylim(-2, 102)
        ax.grid(alpha=0.3)
    axes[0][-1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# --- the full report: lightgrid report --to DIR --------------------------------------
# Every figure and table the thesis reports (spec, Metrics), from the flat
# per-run table runs.parquet (or, without one, from the result files or the
# summaries): a Markdown report, a CSV per table and PNG figures, each
# stating its sample size.

Z95 = 1.959963984540054                # the normal quantile of a two-sided 95 % interval
# What makes runs of one learner comparable: the runs of a case differ only in their seed.
# evaluate_every/evaluate_steps: the evaluation phases convergence is read on (0: none, the online criterion).
CONDITION = ("setting", "environment", "rho", "channel", "iterations", "loss", "auth", "adversary", "reboot",
             "defines", "evaluate_every", "evaluate_steps")
OPTIONAL_DEFAULTS = {"channel": "ideal", "loss": 0.0, "auth": True, "adversary": "", "reboot": "", "defines": "",
                     "evaluate_every": 0, "evaluate_steps": 0}
REQUIRED = ("algorithm", "setting", "environment", "iterations", "converged", "convergence_iteration")
LINE_STYLES = ("-", "--", "-.", ":")
# The thesis's sensitivity studies: the -D parameter, how its values read, and
# the values to sweep when the table holds none.
STUDIES = (
    ("gamma", "discount factor gamma", ("DRL_GAMMA16",), lambda v: "%.2g" % (v / 65536.0), "32768,58982"),
    ("alpha", "learning rate alpha (floor)", ("DRL_ALPHA_SHIFT", "DRL_CQL_ALPHA_SHIFT"),
     lambda v: "1/%d" % (1 << v), "3,6"),
    ("epsilon", "exploration floor epsilon", ("DRL_EPSILON_FLOOR16",), lambda v: "%.2g" % (v / 65536.0), "655,0"),
)


class ReportError(experiment.ExperimentError):
    pass


def wilson(k, n):
    """The Wilson score 95 % interval of a proportion k/n, as (low, high) in
    [0, 1]; (nan, nan) for no runs. Unlike the normal interval it stays
    inside [0, 1] and is not empty at k = 0 or k = n."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    centre = (p + Z95 ** 2 / (2 * n)) / (1 + Z95 ** 2 / n)
    half = Z95 * math.sqrt(p * (1 - p) / n + Z95 ** 2 / (4 * n * n)) / (1 + Z95 ** 2 / n)
    # Clamped so the interval brackets p exactly at k = 0 and k = n despite rounding.
    return (max(0.0, min(p, centre - half)), min(1.0, max(p, centre + half)))


def mean_interval(values):
    """(mean, low, high): the mean of per-run values with a normal 95 %
    interval (nan bounds for fewer than two runs)."""
    values = [float(v) for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    if not values:
        return (math.nan, math.nan, math.nan)
    m = sum(values) / len(values)
    if len(values) < 2:
        return (m, math.nan, math.nan)
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))
    half = Z95 * sd / math.sqrt(len(values))
    return (m, m - half, m + half)


def check_results_dir(out_dir):
    """ReportError unless out_dir is a directory this process can list."""
    if not os.path.exists(out_dir):
        raise ReportError("results directory %s does not exist (give the one `lightgrid run -o` wrote to)" % out_dir)
    if not os.path.isdir(out_dir):
        raise ReportError("results directory %s is not a directory" % out_dir)
    try:
        return sorted(os.listdir(out_dir))
    except OSError as e:
        raise ReportError("results directory %s cannot be read (%s)" % (out_dir, e.strerror))


def _first_line(e):
    text = str(e).strip()
    return text.splitlines()[0] if text else type(e).__name__


def _shown(path):
    """A path as a report names it: from the checkout's top when inside it,
    so a committed report does not carry the machine's directories."""
    path = os.path.abspath(path)
    return os.path.relpath(path, paths.ROOT) if path.startswith(paths.ROOT + os.sep) else path


def load_runs(out_dir):
    """(runs, source): the per-run table as a pandas DataFrame, from
    runs.parquet, else from the result files; (None, summaries) when the
    directory holds only summaries. ReportError when it holds none of them
    or a file is unreadable or corrupt."""
    import pandas
    names = check_results_dir(out_dir)
    table = os.path.join(out_dir, experiment.TABLE)
    if experiment.TABLE in names:
        try:
            runs = pandas.read_parquet(table)
        except Exception as e:              # pyarrow's errors have no common base class
            raise ReportError("%s is not a readable Parquet table (%s)" % (table, _first_line(e)))
        source = _shown(table)
    else:
        results = []
        for name in names:
            if experiment.is_result_name(name):
                path = os.path.join(out_dir, name)
                try:
                    with open(path) as f:
                        r = json.load(f)
                except (OSError, ValueError) as e:
                    raise ReportError("result file %s is not readable JSON (%s)" % (path, _first_line(e)))
                if isinstance(r, dict) and "params_hash" in r:
                    results.append(experiment.table_row(r, name))
        if not results:
            summaries = load_summaries(out_dir)
            return None, summaries
        runs = pandas.DataFrame(results)
        source = "%d result files in %s" % (len(results), _shown(out_dir))
    missing = [c for c in REQUIRED if c not in runs.columns]
    if missing:
        raise ReportError("%s has no column %s: not a table `lightgrid run` wrote" % (source, ", ".join(missing)))
    if runs.empty:
        raise ReportError("%s holds no runs" % source)
    return normalise(runs), source


def normalise(runs):
    """The table with every condition column present and comparable:
    defaults for columns older tables lack, no rho in the deterministic room
    (where it means nothing), empty strings for no adversary/reboot/-D."""
    runs = runs.copy()
    for column, default in OPTIONAL_DEFAULTS.items():
        if column not in runs.columns:
            runs[column] = default
        runs[column] = runs[column].where(runs[column].notna(), default)
    if "rho" not in runs.columns:
        runs["rho"] = math.nan
    runs["rho"] = runs["rho"].astype(float).where(runs["environment"] != "deterministic", math.nan)
    runs["setting"] = runs["setting"].astype(str)
    runs["evaluate_every"] = runs["evaluate_every"].astype(int)
    runs["evaluate_steps"] = runs["evaluate_steps"].astype(int).where(runs["evaluate_every"] > 0, 0)
    runs["converged"] = runs["converged"].astype(bool)
    if "setting_name" not in runs.columns:
        runs["setting_name"] = runs["setting"].map(lambda s: "Setting %s" % s if s.isdigit() else s)
    return runs


def _setting_key(s):
    return (not s.isdigit(), int(s) if s.isdigit() else 0, s)


def condition_key(c):
    return (_setting_key(str(c["setting"])), c["environment"], -1 if _nan(c["rho"]) else c["rho"], c["channel"],
            c["iterations"], c["loss"], not c["auth"], str(c["adversary"]), str(c["reboot"]), str(c["defines"]),
            c["evaluate_every"], c["evaluate_steps"])


def _nan(v):
    return v is None or (isinstance(v, float) and math.isnan(v))


def condition_of(case):
    return tuple(case[k] if not _nan(case[k]) else None for k in CONDITION)


def condition_title(c):
    """How a figure or table names a condition, e.g. "Setting 2, full (rho 0.2), ideal channel, 2,000 iterations"."""
    env = c["environment"] + ("" if _nan(c["rho"]) else " (rho %g)" % c["rho"])
    extra = []
    if c["loss"]:
        extra.append("link loss %g" % c["loss"])
    if not c["auth"]:
        extra.append("no authentication")
    if c["adversary"]:
        extra.append("adversary %s" % c["adversary"])
    if c["reboot"]:
        extra.append("reboots %s" % c["reboot"])
    if c["defines"]:
        extra.append(c["defines"])
    extra.append("greedy policy evaluated every %d iterations (%d steps)" % (c["evaluate_every"], c["evaluate_steps"])
                 if c["evaluate_every"] else "online criterion")
    return ", ".join([c.get("setting_name") or "Setting %s" % c["setting"], env, "%s channel" % c["channel"],
                      "{:,} iterations".format(int(c["iterations"]))] + extra)


def condition_slug(c):
    """A file name part naming a condition: setting2-full-rho0.2-ideal-n2000[-...]."""
    words = [experiment.setting_label(c["setting"]), c["environment"]]
    if not _nan(c["rho"]):
        words.append("rho%g" % c["rho"])
    words += [c["channel"], "n%d" % int(c["iterations"])]
    if c["loss"]:
        words.append("loss%g" % c["loss"])
    if not c["auth"]:
        words.append("noauth")
    for k in ("adversary", "reboot"):
        if c[k]:
            words.append("%s-%s" % (k, c[k]))
    words += [d[2:] for d in str(c["defines"]).split()]
    phases = experiment.phases_label(c["evaluate_every"], c["evaluate_steps"])
    if phases:
        words.append(phases)
    return re.sub(r"[^A-Za-z0-9_.=-]+", "-", "-".join(words))


def title_of(algorithm):
    try:
        return learners.get(algorithm).title
    except learners.LearnerError:
        return algorithm


def defines_dict(text):
    out = {}
    for word in str(text or "").split():
        name, _, value = word[2:].partition("=")
        out[name] = value
    return out


def define_value(text):
    """A -D value as a number (suffixes such as U and UL dropped), or None."""
    m = re.match(r"^(-?(?:0[xX][0-9a-fA-F]+|[0-9]+))[uUlL]*$", str(text))
    return int(m.group(1), 0) if m else None


def _column(frame, name):
    return frame[name] if name in frame.columns else None


def _bytes_per_iteration(out_dir, runs):
    """{result file: (payload bytes sent, received, radio bytes sent) per
    iteration}, from the table's columns; a table written before it held
    the radio's bytes (radio_tx_bytes) has them read from its result files."""
    out = {}
    if "file" not in runs.columns:
        return out
    if "radio_tx_bytes" in runs.columns:
        n = runs["iterations_run"].where(runs["iterations_run"].notna(), runs["iterations"]) \
            if "iterations_run" in runs.columns else runs["iterations"]
        for f, sent, received, radio, its in zip(runs["file"], runs["messages_bytes_sent"],
                                                 runs["messages_bytes_received"], runs["radio_tx_bytes"], n):
            if its and not any(v is None or v != v for v in (sent, received, radio)):
                out[f] = (sent / its, received / its, radio / its)
        return out
    for name in runs["file"]:
        try:
            with open(os.path.join(out_dir, name)) as f:
                r = json.load(f)
            kinds = r["messages"]["by_kind"]
            n = r.get("iterations_run") or r["iterations"]
            out[name] = (sum(k["bytes_sent"] for k in kinds) / n, sum(k["bytes_received"] for k in kinds) / n,
                         sum(m["radio"]["tx_bytes"] for m in r["motes"]) / n)
        except (OSError, ValueError, KeyError, TypeError, ZeroDivisionError):
            continue
    return out


def _median_iqr(values):
    import numpy
    if not len(values):
        return (math.nan, math.nan, math.nan, math.nan)
    a = numpy.asarray(values, dtype=float)
    q25, med, q75 = numpy.percentile(a, [25, 50, 75])
    return (float(med), float(q25), float(q75), float(a.mean()))


def cases_from_runs(runs, out_dir):
    """A dict per case (learner x condition): its sample size and every statistic the report shows."""
    bytes_of = _bytes_per_iteration(out_dir, runs)
    cases = []
    online = "online_converged" in runs.columns
    for key, g in runs.groupby(["algorithm"] + list(CONDITION), dropna=False, sort=False):
        c = dict(zip(["algorithm"] + list(CONDITION), key))
        c["setting_name"] = g["setting_name"].iloc[0]
        n = len(g)
        conv = sorted(int(v) for v in g.loc[g["converged"], "convergence_iteration"])
        c.update(runs=n, converged=len(conv), convergence=conv)
        c["median"], c["q25"], c["q75"], c["mean"] = _median_iqr(conv)
        if online:
            # Results written before the online criterion had its own columns
            # read it in `converged` (as experiment.summarize says).
            on = g["online_converged"].where(g["online_converged"].notna(), g["converged"]).astype(bool)
            at = g["online_convergence_iteration"] if "online_convergence_iteration" in g.columns else \
                g["convergence_iteration"].where(False)
            at = at.where(g["online_converged"].notna(), g["convergence_iteration"])
            its = [int(v) for v in at[on].dropna()]
            c["online_converged"] = int(on.sum())
            c["online_median"] = _median_iqr(its)[0]
        if "final_evaluation_optimal" in g.columns and g["final_evaluation_optimal"].notna().any():
            # Runs with evaluation phases: the share whose last phase ended on an optimal joint action.
            final = g["final_evaluation_optimal"].dropna().astype(bool)
            c["final_optimal"], c["final_optimal_runs"] = int(final.sum()), len(final)
        for column in ("greedy_optimal_fraction", "performed_optimal_fraction", "messages_per_iteration",
                       "mean_global_reward", "cells_dark", "cells_lit_once", "cells_overlit", "lamp_energy"):
            values = _column(g, column)
            c[column] = mean_interval(values.tolist()) if values is not None else (math.nan,) * 3
        for part in ("total", "cpu", "radio", "led"):
            values = _column(g, "energy_joules_" + part)
            # Unknown (null) for one run is unknown for the case: a mean of the others would mislead.
            c["energy_" + part] = math.nan if values is None or values.isna().any() else float(values.mean())
        got = [bytes_of[f] for f in g["file"] if f in bytes_of] if "file" in g.columns else []
        c["bytes_runs"] = len(got)
        for i, what in enumerate(("payload_bytes_sent", "payload_bytes_received", "radio_bytes_sent")):
            c[what] = sum(b[i] for b in got) / len(got) if got else math.nan
        cases.append(c)
    return sorted(cases, key=lambda c: (condition_key(c), learners.rank(c["algorithm"])))


def cases_from_summaries(summaries):
    """Cases from summaries alone: no per-run values, so no interquartile
    range, no bytes, no intervals on means; the curve is the summary's."""
    cases = []
    for s in summaries:
        c = {"algorithm": s["algorithm"], "setting": str(s["setting"]), "environment": s["environment"],
             "rho": s.get("rho") if s.get("rho") is not None else math.nan, "channel": s.get("channel", "ideal"),
             "iterations": s["iterations"], "loss": 0.0, "auth": s.get("auth", True),
             "adversary": s.get("adversary") or "", "reboot": s.get("reboot") or "",
             "defines": s.get("defines") or "", "setting_name": s.get("setting_name"),
             "evaluate_every": s.get("evaluate_every") or 0,
             "evaluate_steps": (s.get("evaluate_steps") or 0) if s.get("evaluate_every") else 0}
        n = s["runs"]
        c.update(runs=n, converged=int(round(s["converged_fraction"] * n)), convergence=None,
                 curve=s.get("convergence_curve") or [])
        if s.get("online_converged_fraction") is not None:
            c["online_converged"] = int(round(s["online_converged_fraction"] * n))
            c["online_median"] = math.nan
        med = s.get("median_convergence_iteration")
        c.update(median=math.nan if med is None else med, q25=math.nan, q75=math.nan,
                 mean=math.nan if s.get("mean_convergence_iteration") is None else s["mean_convergence_iteration"])
        nan3 = (math.nan,) * 3
        for column, value in (("greedy_optimal_fraction", s.get("greedy_optimal_fraction")),
                              ("messages_per_iteration", s.get("messages_per_iteration")),
                              ("mean_global_reward", s.get("mean_global_reward")),
                              ("lamp_energy", s.get("lamp_energy")),
                              ("cells_dark", (s.get("cells") or {}).get("dark")),
                              ("cells_lit_once", (s.get("cells") or {}).get("lit_once")),
                              ("cells_overlit", (s.get("cells") or {}).get("overlit"))):
            c[column] = nan3 if value is None else (value, math.nan, math.nan)
        c["performed_optimal_fraction"] = nan3
        parts = s.get("energy_joules_parts") or {}
        c["energy_total"] = math.nan if s.get("energy_joules_total") is None else s["energy_joules_total"]
        for part in ("cpu", "radio", "led"):
            c["energy_" + part] = math.nan if parts.get(part) is None else parts[part]
        c["bytes_runs"] = 0
        for what in ("payload_bytes_sent", "payload_bytes_received", "radio_bytes_sent"):
            c[what] = math.nan
        cases.append(c)
    return sorted(cases, key=lambda c: (condition_key(c), learners.rank(c["algorithm"])))


def curve(case):
    """[(iteration, fraction of the case's runs converged by then)] from
    iteration 0 to the run's last, a point wherever the fraction steps up:
    non-decreasing, as a share of runs converged by t can only grow with t."""
    n, its = case["runs"], int(case["iterations"])
    if case["convergence"] is None:           # from a summary: its own points
        return [(0, 0.0)] + [(int(t), float(f)) for t, f in case["curve"]]
    out = [(0, 0.0)]
    for i, t in enumerate(case["convergence"]):
        if t == out[-1][0]:
            out[-1] = (t, (i + 1) / n)
        else:
            out.append((t, (i + 1) / n))
    if out[-1][0] < its:
        out.append((its, out[-1][1]))
    return out


# --- formatting ---

def _fmt(v, fmt="%.1f"):
    return "-" if _nan(v) else fmt % v


def _pct_ci(k, n, unit=""):
    if not n:
        return "-"
    lo, hi = wilson(k, n)
    # A share that is not all or none never reads 100.0 or 0.0: 1,999 of 2,000 is 99.95.
    decimals = 1
    while 0 < k < n and decimals < 4 and round(100.0 * k / n, decimals) in (0.0, 100.0):
        decimals += 1
    return "%.*f%s [%.1f, %.1f]" % (decimals, 100.0 * k / n, unit, 100 * lo, 100 * hi)


def _mean_ci(m, scale=100.0, fmt="%.1f"):
    mean, lo, hi = m
    if _nan(mean):
        return "-"
    if _nan(lo):
        return fmt % (scale * mean)
    return (fmt + " [" + fmt + ", " + fmt + "]") % (scale * mean, scale * lo, scale * hi)


def _median_iqr_text(c):
    if _nan(c["median"]):
        return "-"
    if _nan(c["q25"]):
        return "%.0f" % c["median"]
    return "%.0f [%.0f, %.0f]" % (c["median"], c["q25"], c["q75"])


def _md_table(out, header, rows):
    out.write("| " + " | ".join(header) + " |\n")
    out.write("|" + " --- |" * len(header) + "\n")
    for r in rows:
        out.write("| " + " | ".join(str(x) for x in r) + " |\n")
    out.write("\n")


def _write_csv(path, header, rows):
    import csv as csvlib
    with open(path, "w", newline="") as f:
        w = csvlib.writer(f, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            w.writerow(["" if _nan(x) else (round(x, 6) if isinstance(x, float) else x) for x in r])


def _by_condition(cases):
    groups = []
    for c in cases:
        k = condition_of(c)
        if not groups or groups[-1][0] != k:
            groups.append((k, []))
        groups[-1][1].append(c)
    return [g for _, g in groups]


def _n_text(group, each="learner"):
    ns = sorted({c["runs"] for c in group})
    per = "%d runs" % ns[0] if len(ns) == 1 else "%d-%d runs" % (ns[0], ns[-1])
    return "n = %s per %s, %d in all" % (per, each, sum(c["runs"] for c in group))


CONDITION_CSV = CONDITION


def _cond_cells(c):
    return [c[k] for k in CONDITION_CSV]


# --- figures ---

def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def learner_style(algorithm):
    """(colour, line style) of a learner, the same in every figure: from its
    place in DRL_ORDER, so that no two learners share both."""
    names = learners.names()
    i = names.index(algorithm) if algorithm in names else len(names) + sum(map(ord, algorithm))
    colours = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
               "#bcbd22", "#17becf")
    return colours[i % len(colours)], LINE_STYLES[i % len(LINE_STYLES)]


def _save(fig, path):
    # No Software or date chunk: the same table gives the same bytes.
    fig.savefig(path, dpi=100, bbox_inches="tight", metadata={"Software": None})
    _pyplot().close(fig)


def _legend_outside(ax):
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, frameon=False)


def convergence_figure(group, path):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for c in group:
        colour, style = learner_style(c["algorithm"])
        pts = curve(c)
        ax.step([p[0] for p in pts], [100 * p[1] for p in pts], where="post", color=colour, linestyle=style,
                linewidth=1.6, label="%s (n = %d)" % (title_of(c["algorithm"]), c["runs"]))
    ax.set_xlabel("iteration")
    ax.set_ylabel("runs converged (%)")
    ax.set_ylim(-2, 102)
    ax.set_xlim(0, int(group[0]["iterations"]))
    ax.grid(alpha=0.3)
    ax.set_title("%s\nruns converged by iteration; %s" % (condition_title(group[0]), _n_text(group)), fontsize=9)
    _legend_outside(ax)
    _save(fig, path)


def proportion_figure(series, xlabel, title, path, categorical=False):
    """Converged % against a parameter, one line per learner with Wilson 95 %
    error bars: series {algorithm: [(x, x label, k, n)]}."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    labels = sorted({(p[0], p[1]) for pts in series.values() for p in pts})
    position = {x: i for i, (x, _) in enumerate(labels)}
    for a in sorted(series, key=learners.rank):
        pts = sorted(series[a])
        xs = [position[p[0]] if categorical else p[0] for p in pts]
        ys = [100.0 * p[2] / p[3] for p in pts]
        cis = [wilson(p[2], p[3]) for p in pts]
        low = [y - 100 * lo for y, (lo, _) in zip(ys, cis)]
        high = [100 * hi - y for y, (_, hi) in zip(ys, cis)]
        colour, style = learner_style(a)
        ns = sorted({p[3] for p in pts})
        ax.errorbar(xs, ys, yerr=[low, high], color=colour, linestyle=style, marker="o", markersize=4, capsize=3,
                    linewidth=1.4, label="%s (n = %s per point)" % (title_of(a), "/".join(map(str, ns))))
    if categorical:
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels([l for _, l in labels])
    ax.set_xlabel(xlabel)
    ax.set_ylabel("runs converged (%), 95 % CI")
    ax.set_ylim(-2, 102)
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=9)
    _legend_outside(ax)
    _save(fig, path)


def energy_figure(group, path):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    names = [title_of(c["algorithm"]) for c in group]
    bottom = [0.0] * len(group)
    for part, label, colour in (("cpu", "CPU", "#4c72b0"), ("radio", "radio", "#dd8452"), ("led", "LEDs", "#55a868")):
        values = [0.0 if _nan(c["energy_" + part]) else c["energy_" + part] for c in group]
        ax.bar(range(len(group)), values, bottom=bottom, color=colour, label=label,
               hatch={"cpu": "", "radio": "//", "led": ".."}[part], edgecolor="white")
        bottom = [b + v for b, v in zip(bottom, values)]
    for i, c in enumerate(group):
        if _nan(c["energy_cpu"]):
            ax.annotate("CPU unknown", (i, bottom[i]), ha="center", va="bottom", fontsize=7)
    ax.set_xticks(range(len(group)))
    ax.set_xticklabels(names, rotation=30, ha="right")
    ax.set_ylabel("joules, all motes, mean per run")
    ax.set_title("%s\nenergy per run by part; %s" % (condition_title(group[0]), _n_text(group)), fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    _legend_outside(ax)
    _save(fig, path)


def application_figure(group, path):
    plt = _pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.0, 3.8))
    xs = range(len(group))
    names = [title_of(c["algorithm"]) for c in group]
    means = [c["mean_global_reward"][0] for c in group]
    errs = [[0 if _nan(c["mean_global_reward"][1]) else m - c["mean_global_reward"][1] for c, m in zip(group, means)],
            [0 if _nan(c["mean_global_reward"][2]) else c["mean_global_reward"][2] - m for c, m in zip(group, means)]]
    left.bar(xs, means, yerr=errs, capsize=3, color=[learner_style(c["algorithm"])[0] for c in group])
    left.set_ylabel("mean global reward (95 % CI)")
    bottom = [0.0] * len(group)
    for column, label, colour in (("cells_lit_once", "lit once", "#f2c744"), ("cells_overlit", "over-lit", "#d62728"),
                                  ("cells_dark", "dark", "#333333")):
        values = [0.0 if _nan(c[column][0]) else 100 * c[column][0] for c in group]
        right.bar(xs, values, bottom=bottom, color=colour, label=label)
        bottom = [b + v for b, v in zip(bottom, values)]
    right.set_ylabel("cells, mean over iterations (%)")
    for ax in (left, right):
        ax.set_xticks(list(xs))
        ax.set_xticklabels(names, rotation=30, ha="right")
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle("%s\napplication level; %s" % (condition_title(group[0]), _n_text(group)), fontsize=9)
    _legend_outside(right)
    _save(fig, path)


# --- the report ---

def _rho_series(cases):
    """Full-room cases grouped by everything but rho: [(group cases, {algorithm: [(rho, label, k, n)]})]."""
    out = {}
    for c in cases:
        if c["environment"] != "full" or _nan(c["rho"]):
            continue
        key = tuple(v for k, v in zip(CONDITION, condition_of(c)) if k != "rho")
        out.setdefault(key, []).append(c)
    found = []
    for key in sorted(out, key=lambda k: condition_key(out[k][0])):
        series = {}
        for c in out[key]:
            series.setdefault(c["algorithm"], []).append((c["rho"], "%g" % c["rho"], c["converged"], c["runs"]))
        found.append((out[key], series))
    return found


def _by_learner_and_rho(c):
    return (learners.rank(c["algorithm"]), c["rho"])


def study_points(algorithm, defines, names, study=None):
    """[(name, value, text)]: the points of a study (its -D parameters
    `names`) that a run built with `defines` is: each of them it sets, or,
    built with no -D at all by a learner that takes the study, the learner's
    default (learners.Learner.defaults)."""
    d = defines_dict(defines)
    if d or study is None:
        return [(name, define_value(d[name]), d[name]) for name in names if name in d]
    try:
        learner = learners.get(algorithm)
    except learners.LearnerError:
        return []
    name = learner.studies.get(study)
    if name not in names:
        return []
    return [(name, learner.defaults[study], "default %d" % learner.defaults[study])]


def _sensitivity(cases, names, study=None):
    """Cases that differ only in one of the -D parameters `names`: [(name,
    group cases, {algorithm: [(value, label, k, n)]})], a group per
    condition (other -D values kept) with at least two values. A case built
    with no -D at all is, for the learners that take the study's parameter,
    its point at the learner's default (learners.Learner.defaults)."""
    groups = {}
    for c in cases:
        d = defines_dict(c["defines"])
        for name, value, text in study_points(c["algorithm"], c["defines"], names, study):
            rest = " ".join("-D%s=%s" % kv for kv in sorted(d.items()) if kv[0] != name)
            key = (name,) + tuple(rest if k == "defines" else v for k, v in zip(CONDITION, condition_of(c)))
            groups.setdefault(key, []).append((value, text, c))
    found = []
    for key in sorted(groups, key=lambda k: (k[0], condition_key(groups[k][0][2]))):
        members = groups[key]
        if len({v for v, _, _ in members}) < 2:
            continue
        found.append((key[0], [m[2] for m in members], members))
    return found


def write_report(out_dir, to_dir, with_memory=True, baseline=None):
    """The report of the runs in out_dir, written into to_dir: report.md,
    a CSV per table and PNG figures. Returns the files written (paths).
    baseline, (runs, what they are), adds runs of another table: the
    default builds' runs of a sensitivity study that another sweep made."""
    runs, source = load_runs(out_dir)
    if baseline is not None and runs is not None and len(baseline[0]):
        import pandas
        runs = normalise(pandas.concat([runs, baseline[0]], ignore_index=True))
        source = "%s and %s" % (source, baseline[1])
    if runs is None:
        cases = cases_from_summaries(source)
        source = "%d summaries (summary-*.json) in %s: no per-run table, so no interquartile ranges, bytes or " \
                 "intervals on means" % (len(cases), out_dir)
    else:
        cases = cases_from_runs(runs, out_dir)
    try:
        os.makedirs(to_dir, exist_ok=True)
    except OSError as e:
        raise ReportError("cannot make the report directory %s (%s)" % (to_dir, e.strerror))
    if not os.access(to_dir, os.W_OK):
        raise ReportError("the report directory %s is not writable" % to_dir)
    written = []
    md = []

    def path(name):
        p = os.path.join(to_dir, name)
        written.append(p)
        return p

    def figure(name, draw, *args, **options):
        draw(*args, path(name), **options)
        md.append("![%s](%s)\n\n" % (name, name))

    groups = _by_condition(cases)
    total = sum(c["runs"] for c in cases)
    md.append("# Light-grid results\n\nFrom %s: %d runs, %d cases (learner x condition), %d condition%s. "
              "Every percentage has its Wilson 95 %% confidence interval in brackets; convergence iterations are "
              "the median and, in brackets, the interquartile range (25th-75th percentile) among converged runs; "
              "n is the number of runs.\n\n"
              % (source, total, len(cases), len(groups), "" if len(groups) == 1 else "s"))
    online = any("online_converged" in c for c in cases)
    final = any("final_optimal" in c for c in cases)

    # Convergence.
    md.append("## Convergence\n\nA run converged at iteration t when the greedy joint action is optimal at t and "
              "ever after (experiment.py's `converged`, `convergence_iteration`)%s. Greedy optimal: the mean share "
              "of iterations whose greedy joint action is optimal, with a normal 95 %% interval over runs.\n\n"
              % ("; online: the old online criterion (`online_converged`), for comparison" if online else ""))
    header = ["learner", "runs (n)", "converged % [95 % CI]", "median convergence [IQR]", "mean convergence"]
    if online:
        header += ["online converged % [95 % CI]", "online median convergence"]
    if final:
        header.append("final evaluation optimal % [95 % CI]")
    header.append("greedy optimal % [95 % CI]")
    csv_rows = []
    for g in groups:
        md.append("### %s\n\n%s.\n\n" % (condition_title(g[0]), _n_text(g)))
        rows = []
        for c in g:
            row = [title_of(c["algorithm"]), c["runs"], _pct_ci(c["converged"], c["runs"]), _median_iqr_text(c),
                   _fmt(c["mean"], "%.0f")]
            lo, hi = wilson(c["converged"], c["runs"])
            crow = [c["algorithm"]] + _cond_cells(c) + [c["runs"], c["converged"],
                                                        100.0 * c["converged"] / c["runs"], 100 * lo, 100 * hi,
                                                        c["median"], c["q25"], c["q75"], c["mean"]]
            if online:
                k = c.get("online_converged", 0)
                olo, ohi = wilson(k, c["runs"])
                row += [_pct_ci(k, c["runs"]), _fmt(c.get("online_median", math.nan), "%.0f")]
                crow += [100.0 * k / c["runs"], 100 * olo, 100 * ohi, c.get("online_median", math.nan)]
            if final:
                if "final_optimal" in c:
                    k, m = c["final_optimal"], c["final_optimal_runs"]
                    flo, fhi = wilson(k, m)
                    row.append(_pct_ci(k, m))
                    crow += [100.0 * k / m, 100 * flo, 100 * fhi]
                else:
                    row.append("-")
                    crow += [math.nan] * 3
            row.append(_mean_ci(c["greedy_optimal_fraction"]))
            crow += [100 * x for x in c["greedy_optimal_fraction"]]
            rows.append(row)
            csv_rows.append(crow)
        _md_table_to(md, header, rows)
        figure("convergence-%s.png" % condition_slug(g[0]), convergence_figure, g)
    _write_csv(path("convergence.csv"), ["algorithm"] + list(CONDITION_CSV) + [
        "runs", "converged", "converged_percent", "converged_ci_low", "converged_ci_high",
        "median_convergence_iteration", "convergence_iteration_q25", "convergence_iteration_q75",
        "mean_convergence_iteration"] + (["online_converged_percent", "online_ci_low", "online_ci_high",
                                          "online_median_convergence_iteration"] if online else []) +
        (["final_evaluation_optimal_percent", "final_evaluation_optimal_ci_low",
          "final_evaluation_optimal_ci_high"] if final else []) +
        ["greedy_optimal_percent", "greedy_optimal_ci_low", "greedy_optimal_ci_high"], csv_rows)
    curve_rows = [[c["algorithm"]] + _cond_cells(c) + [c["runs"], t, f] for c in cases for t, f in curve(c)]
    _write_csv(path("curves.csv"), ["algorithm"] + list(CONDITION_CSV) + ["runs", "iteration", "converged_fraction"],
               curve_rows)
    md.append("The curves' points: curves.csv (the fraction of runs converged by each iteration where "
              "it steps up).\n\n")

    # Messages and bytes.
    md.append("## Messages and bytes per iteration\n\nMeans over runs. Messages: packets the motes sent. "
              "Payload bytes: the learner's messages as the motes counted them (sent, received); radio bytes: "
              "whole frames on the air. The table has each message kind's counts and bytes as columns "
              "(messages_KIND_bytes_sent, ...); n bytes says how many runs had bytes.\n\n")
    header = ["learner", "runs (n)", "messages / iteration", "payload B sent / iteration",
              "payload B received / iteration", "radio B sent / iteration", "n bytes"]
    csv_rows = []
    for g in groups:
        md.append("### %s\n\n%s.\n\n" % (condition_title(g[0]), _n_text(g)))
        _md_table_to(md, header, [[title_of(c["algorithm"]), c["runs"], _fmt(c["messages_per_iteration"][0], "%.2f"),
                                   _fmt(c["payload_bytes_sent"], "%.1f"), _fmt(c["payload_bytes_received"], "%.1f"),
                                   _fmt(c["radio_bytes_sent"], "%.1f"), c["bytes_runs"]] for c in g])
        csv_rows += [[c["algorithm"]] + _cond_cells(c) + [c["runs"], c["messages_per_iteration"][0],
                                                          c["payload_bytes_sent"], c["payload_bytes_received"],
                                                          c["radio_bytes_sent"], c["bytes_runs"]] for c in g]
    _write_csv(path("messages.csv"), ["algorithm"] + list(CONDITION_CSV) + [
        "runs", "messages_per_iteration", "payload_bytes_sent_per_iteration", "payload_bytes_received_per_iteration",
        "radio_bytes_sent_per_iteration", "runs_with_bytes"], csv_rows)

    # Energy.
    md.append("## Energy\n\nJoules of all motes over a run, the mean of the runs, split into CPU, radio and LEDs "
              "(Mica2 model). \"-\": unknown (runs without `--energy`'s handler table, or a learner without a "
              "Mica2 image).\n\n")
    header = ["learner", "runs (n)", "total J", "CPU J", "radio J", "LEDs J"]
    csv_rows = []
    for g in groups:
        md.append("### %s\n\n%s.\n\n" % (condition_title(g[0]), _n_text(g)))
        _md_table_to(md, header, [[title_of(c["algorithm"]), c["runs"]] +
                                  [_fmt(c["energy_" + p]) for p in ("total", "cpu", "radio", "led")] for c in g])
        csv_rows += [[c["algorithm"]] + _cond_cells(c) + [c["runs"]] +
                     [c["energy_" + p] for p in ("total", "cpu", "radio", "led")] for c in g]
        figure("energy-%s.png" % condition_slug(g[0]), energy_figure, g)
    _write_csv(path("energy.csv"), ["algorithm"] + list(CONDITION_CSV) + [
        "runs", "energy_joules_total", "energy_joules_cpu", "energy_joules_radio", "energy_joules_led"], csv_rows)

    # Application level.
    md.append("## Application level\n\nMeans over runs with normal 95 % intervals: the global reward per "
              "iteration, the shares of cells lit once, over-lit and dark over the iterations, and lamp energy "
              "(sum of e over the iterations).\n\n")
    header = ["learner", "runs (n)", "mean global reward", "lit once %", "over-lit %", "dark %", "lamp energy"]
    csv_rows = []
    for g in groups:
        md.append("### %s\n\n%s.\n\n" % (condition_title(g[0]), _n_text(g)))
        _md_table_to(md, header, [[title_of(c["algorithm"]), c["runs"], _mean_ci(c["mean_global_reward"], 1.0),
                                   _mean_ci(c["cells_lit_once"]), _mean_ci(c["cells_overlit"]),
                                   _mean_ci(c["cells_dark"]), _mean_ci(c["lamp_energy"], 1.0, "%.0f")] for c in g])
        for c in g:
            row = [c["algorithm"]] + _cond_cells(c) + [c["runs"]]
            for column, scale in (("mean_global_reward", 1.0), ("cells_lit_once", 100.0), ("cells_overlit", 100.0),
                                  ("cells_dark", 100.0), ("lamp_energy", 1.0)):
                row += [scale * x for x in c[column]]
            csv_rows.append(row)
        figure("application-%s.png" % condition_slug(g[0]), application_figure, g)
    _write_csv(path("application.csv"), ["algorithm"] + list(CONDITION_CSV) + ["runs"] +
               ["%s%s" % (m, s) for m in ("mean_global_reward", "lit_once_percent", "overlit_percent",
                                          "dark_percent", "lamp_energy") for s in ("", "_ci_low", "_ci_high")],
               csv_rows)

    # Memory.
    md.append("## Memory\n\nRAM per mote the learner takes, read from the symbol table of its simulator build "
              "(one build per learner and setting, n = 1: a measurement, not a sample): its declared tables and "
              "every variable of lib/drl's modules. Beside it, the whole Mica2 mote image's flash (ROM: .text + "
              ".data) and static RAM (.data + .bss), from `avr-size` of its `make mica2` build; - for a learner "
              "that does not run on a Mica2.\n\n")
    builds = sorted({(c["algorithm"], str(c["setting"])) for c in cases},
                    key=lambda k: (_setting_key(k[1]), learners.rank(k[0])))
    rows = []
    if with_memory:
        for a, s in builds:
            try:
                ram = memory.learner_ram(experiment.build(a, s))
                rom, image_ram = mica2_sizes(a, s)
                rows.append([a, s, ram["tables"], ram["total"], rom, image_ram])
            except (experiment.ExperimentError, learners.LearnerError, simrun.RunError, OSError,
                    subprocess.CalledProcessError, testbed.TestbedError, chip.ChipError) as e:
                rows.append([a, s, math.nan, math.nan, math.nan, math.nan])
                md.append("- %s, setting %s: no figure (%s)\n" % (a, s, _first_line(e)))
        _md_table_to(md, ["learner", "setting", "table RAM B", "learner RAM B", "Mica2 ROM B", "Mica2 RAM B"],
                     [[title_of(a), s, _fmt(t, "%d"), _fmt(r, "%d"), _fmt(rom, "%d"), _fmt(iram, "%d")]
                      for a, s, t, r, rom, iram in rows])
        _write_csv(path("memory.csv"), ["algorithm", "setting", "table_ram_bytes", "learner_ram_bytes",
                                        "mica2_rom_bytes", "mica2_ram_bytes"], rows)
    else:
        md.append("Not measured (--no-memory).\n\n")

    # Convergence against rho.
    md.append("## Convergence against rho (fully stochastic room)\n\n")
    rho_rows = []
    found = _rho_series(cases)
    if not found:
        md.append("The table holds no runs in the fully stochastic room: run e.g. `lightgrid sweep -e full "
                  "--rho 0,0.1,0.2,0.3,0.4`.\n\n")
    for g, series in found:
        c0 = dict(g[0], rho=math.nan)
        title = condition_title(c0).replace("full, ", "full (rho varies), ", 1)
        md.append("### %s\n\n%s.\n\n" % (title, _n_text(g, "learner and rho")))
        _md_table_to(md, ["learner", "rho", "runs (n)", "converged % [95 % CI]", "median convergence [IQR]"],
                     [[title_of(c["algorithm"]), "%g" % c["rho"], c["runs"], _pct_ci(c["converged"], c["runs"]),
                       _median_iqr_text(c)] for c in sorted(g, key=_by_learner_and_rho)])
        for c in sorted(g, key=_by_learner_and_rho):
            lo, hi = wilson(c["converged"], c["runs"])
            rho_rows.append([c["algorithm"]] + _cond_cells(c) + [c["runs"], 100.0 * c["converged"] / c["runs"],
                                                                 100 * lo, 100 * hi, c["median"]])
        figure("rho-%s.png" % condition_slug(c0).replace("-full-", "-full-rho-", 1), proportion_figure, series,
               "rho", "%s\nruns converged against rho; %s" % (title, _n_text(g, "learner and rho")))
    if found:
        _write_csv(path("rho.csv"), ["algorithm"] + list(CONDITION_CSV) + [
            "runs", "converged_percent", "converged_ci_low", "converged_ci_high", "median_convergence_iteration"],
            rho_rows)

    # Sensitivity.
    md.append("## Sensitivity\n\nRuns that differ only in one `-D` parameter (`lightgrid sweep --param`): "
              "converged share and median convergence per learner and value.\n\n")
    sens_rows = []
    studied = set()
    known = {n for _, _, names, _, _ in STUDIES for n in names}
    others = sorted({n for c in cases for n in defines_dict(c["defines"])} - known)
    for key, what, names, label, values in list(STUDIES) + [(n, n, (n,), None, None) for n in others]:
        found = _sensitivity(cases, names, key)
        md.append("### %s\n\n" % what)
        if not found:
            md.append("The table holds no runs that differ only in %s: run e.g. `lightgrid sweep --param %s=%s`.\n\n"
                      % (" or ".join(names), names[0], values or "V1,V2"))
            continue
        for name, g, members in found:
            studied.add(name)
            c0 = dict(g[0], defines=" ".join("-D%s=%s" % kv for kv in sorted(defines_dict(g[0]["defines"]).items())
                                                 if kv[0] != name))

            def shown(value, text):
                return "%s (%s)" % (text, label(value)) if label and value is not None else text
            md.append("#### %s: %s\n\n%s.\n\n" % (name, condition_title(c0), _n_text(g, "learner and value")))
            ordered = sorted(members, key=lambda m: (learners.rank(m[2]["algorithm"]), m[0] if m[0] is not None else 0))
            _md_table_to(md, ["learner", name, "runs (n)", "converged % [95 % CI]", "median convergence [IQR]"],
                         [[title_of(c["algorithm"]), shown(v, t), c["runs"], _pct_ci(c["converged"], c["runs"]),
                           _median_iqr_text(c)] for v, t, c in ordered])
            series = {}
            for v, t, c in members:
                series.setdefault(c["algorithm"], []).append((v if v is not None else 0, shown(v, t), c["converged"],
                                                              c["runs"]))
                lo, hi = wilson(c["converged"], c["runs"])
                sens_rows.append([name, t, c["algorithm"]] + _cond_cells(c) + [
                    c["runs"], 100.0 * c["converged"] / c["runs"], 100 * lo, 100 * hi, c["median"], c["q25"],
                    c["q75"]])
            figure("sensitivity-%s-%s.png" % (name, condition_slug(c0)), proportion_figure, series, name,
                   "%s\nruns converged against %s; %s" % (condition_title(c0), name, _n_text(g, "learner and value")),
                   categorical=True)
    if sens_rows:
        _write_csv(path("sensitivity.csv"), ["parameter", "value", "algorithm"] + list(CONDITION_CSV) + [
            "runs", "converged_percent", "converged_ci_low", "converged_ci_high", "median_convergence_iteration",
            "convergence_iteration_q25", "convergence_iteration_q75"], sens_rows)

    with open(path("report.md"), "w") as f:
        f.write("".join(md))
    # report.md first, then the rest in the order written
    return [written[-1]] + written[:-1]


def _md_table_to(md, header, rows):
    buf = io.StringIO()
    _md_table(buf, header, rows)
    md.append(buf.getvalue())
