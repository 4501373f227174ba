"""docs/results.md: the thesis's protocol (issue 11, item 5), run by
`lightgrid results` as three sweeps and written up with the numbers:

- main: every learner on the deterministic Settings 1-4, 2,000 runs each;
- rho: IL, DVF, OptDRL and FMQ in the fully stochastic room of Setting 2,
  rho 0.1 to 0.4 (rho 0 is the deterministic room of the main sweep), 200
  runs per point;
- sensitivity: every learner on Setting 2 at each value of gamma, the alpha
  floor and the epsilon floor (report.STUDIES), 200 runs per point; a
  learner's default value is its default build, so that point is the main
  sweep's first 200 seeds of Setting 2, not run twice.

Each sweep's results sit in their own directory under --out, so a rerun
reuses every current result and runs only what is missing or stale (a
larger --runs adds seeds). The write-up is report.write_report's tables and
figures per sweep (docs/results/<sweep>/) and docs/results.md, whose last
section compares the learners with tests, not by eye: a Wilson interval on
every share, a rank test on the iterations to converge (a run that never
converged counts as slower than every one that did) and a normal interval on
the difference of mean energies."""

import math
import os
import subprocess
import sys
import time

from . import experiment, learners, paths, report

ITERATIONS = 60000
MAIN_RUNS = 2000
SIDE_RUNS = 200
SETTINGS = ("1", "2", "3", "4")
SIDE_SETTING = "2"
RHO_LEARNERS = ("il", "dvf", "optdrl", "fmq")
RHOS = (0.1, 0.2, 0.3, 0.4)
CLAIM = ("dvf", ("il", "optdrl", "fmq"))      # the thesis: DVF beats these in speed and energy
SIGNIFICANT = 0.05
REPORT_FILES = (".md", ".csv", ".png", ".parquet")      # what write() puts in a sweep's report directory


class ResultsError(experiment.ExperimentError):
    pass


def plan(main_runs=MAIN_RUNS, side_runs=SIDE_RUNS, iterations=ITERATIONS):
    """[(sweep name, lightgrid sweep arguments)]: the protocol's sweeps."""
    everyone = learners.names()
    sweeps = [("main", ["-a", ",".join(everyone), "-s", ",".join(SETTINGS), "--runs", str(main_runs)]),
              ("rho", ["-a", ",".join(RHO_LEARNERS), "-s", SIDE_SETTING, "-e", "full",
                       "--rho", ",".join("%g" % r for r in RHOS), "--runs", str(side_runs)])]
    for study, _, _, _, values in report.STUDIES:
        takers = {}                        # (its -D name, values but the default): the learners that take them
        for a in everyone:
            learner = learners.get(a)
            name = learner.studies.get(study)
            if name:
                # A learner's default value is its default build, run by the main sweep (write() reuses it).
                others = tuple(v for v in values.split(",") if int(v) != learner.defaults[study])
                if others:
                    takers.setdefault((name, others), []).append(a)
        for (name, others), algs in takers.items():
            sweeps.append(("sensitivity", ["-a", ",".join(algs), "-s", SIDE_SETTING, "--runs", str(side_runs),
                                           "--param", "%s=%s" % (name, ",".join(others))]))
    return [(n, args + ["-n", str(iterations)]) for n, args in sweeps]


def seed_from_archive(d, archive):
    """Adds to sweep directory d's runs.parquet the rows of the archived
    table (the copy write() keeps beside the write-up) whose runs d has no
    record of: the sweep reads them as results (runner.plan) where they are
    current, and runs again what they are not. Returns how many it added."""
    if not os.path.isfile(archive):
        return 0
    try:
        known = experiment.table_files(d)
    except experiment.ExperimentError:
        known = set()                      # unreadable: write_table makes it again from the files
    rows = experiment.read_table(os.path.dirname(archive), wanted=lambda n: n not in known and
                                 not os.path.exists(os.path.join(d, n)))
    if not rows:
        return 0
    os.makedirs(d, exist_ok=True)
    experiment.write_table(d, {n: experiment.result_from_row(r) for n, r in rows.items()})
    return len(rows)


def run(out_root, main_runs=MAIN_RUNS, side_runs=SIDE_RUNS, iterations=ITERATIONS, workers=None,
        scheduler=None, quiet=False, archive=None):
    """Runs every sweep of the plan (each a `lightgrid sweep`, which reuses
    current results, those of the tables under `archive`, the write-up's
    directory, too: seed_from_archive); returns {sweep name: its results
    directory}."""
    dirs = {}
    for name, args in plan(main_runs, side_runs, iterations):
        d = os.path.join(out_root, name)
        if archive and name not in dirs:
            added = seed_from_archive(d, os.path.join(archive, name, experiment.TABLE))
            if added and not quiet:
                print("lightgrid results: %d runs of %s read into %s" % (
                    added, os.path.join(archive, name, experiment.TABLE), d), file=sys.stderr)
        cmd = [sys.executable, "-c", "from drl.cli import main; main()", "sweep", "-o", d, "--json"] + args
        if workers:
            cmd += ["-j", str(workers)]
        if scheduler:
            cmd += ["--scheduler", scheduler]
        if quiet:
            cmd.append("-q")
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(
            [os.path.join(paths.ROOT, "tools")] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
        t0 = time.time()
        done = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL)
        if done.returncode != 0:
            raise ResultsError("the %s sweep (lightgrid sweep %s) failed with exit %d; the runs it finished "
                               "are in %s, and the same command resumes from them"
                               % (name, " ".join(args), done.returncode, d))
        if not quiet:
            print("lightgrid results: the %s sweep took %.0f s" % (name, time.time() - t0), file=sys.stderr)
        dirs[name] = d
    return dirs


# --- statistics ----------------------------------------------------------------------

def rank_test(a, b):
    """Two-sided Mann-Whitney U test of samples a and b (normal
    approximation with the tie correction): (p value, the probability that
    a draw of a is below a draw of b, ties counting half)."""
    import numpy as np
    import pandas as pd
    a, b = np.asarray(a, float), np.asarray(b, float)
    n1, n2 = len(a), len(b)
    if n1 == 0 or n2 == 0:
        return (math.nan, math.nan)
    ranks = pd.Series(np.concatenate([a, b])).rank().to_numpy()
    u = ranks[:n1].sum() - n1 * (n1 + 1) / 2          # pairs (x in a, y in b) with x > y, ties half
    below = 1.0 - u / (n1 * n2)
    n = n1 + n2
    _, counts = np.unique(np.concatenate([a, b]), return_counts=True)
    var = n1 * n2 / 12.0 * ((n + 1) - (counts ** 3 - counts).sum() / (n * (n - 1)))
    if var <= 0:
        return (1.0, below)
    z = (u - n1 * n2 / 2.0) / math.sqrt(var)
    return (math.erfc(abs(z) / math.sqrt(2)), below)


def _time_to_converge(frame):
    """Iterations to converge per run, inf for a run that did not."""
    return [float(t) if c else math.inf for c, t in zip(frame["converged"], frame["convergence_iteration"])]


def _runs(d):
    """A sweep's runs.parquet as report reads it (conditions normalised)."""
    if not os.path.isfile(os.path.join(d, experiment.TABLE)):
        raise ResultsError("%s holds no %s: run the sweeps first (lightgrid results)" % (d, experiment.TABLE))
    return report.load_runs(d)[0]


def _at(frame, study, names, value=None):
    """The runs of a sensitivity study (at `value`): those built with one of
    its -D parameters `names`, and those built with no -D by a learner that
    takes the study (its point at the learner's default)."""
    def hit(algorithm, text):
        return any(value is None or v == value for _, v, _ in report.study_points(algorithm, text, names, study))
    if not len(frame):
        return frame
    return frame[[hit(a, t) for a, t in zip(frame["algorithm"], frame["defines"])]]


def _at_default(algorithm, text):
    """Whether a run's -D parameters set one of its learner's studied
    parameters to its default (the default build under another name)."""
    learner = learners.get(algorithm)
    d = report.defines_dict(text)
    return any(name in d and report.define_value(d[name]) == learner.defaults[study]
               for study, name in learner.studies.items())


def default_point(main, side_runs):
    """The main sweep's runs that are also the side sweeps' default point:
    Setting SIDE_SETTING, deterministic room, each learner's first side_runs
    seeds."""
    base = main[(main["setting"] == SIDE_SETTING) & (main["environment"] == "deterministic")]
    return base.sort_values(["algorithm", "seed"]).groupby("algorithm", sort=False).head(side_runs)


def _share(frame):
    return report._pct_ci(int(frame["converged"].sum()), len(frame), unit=" %")


def _median(frame):
    """The median iterations to converge over all runs (a run that never
    converged is slower than any that did), or 'not reached' when fewer
    than half converged; with the quartiles of the converged runs."""
    times = sorted(_time_to_converge(frame))
    if not times:
        return "-"
    med = times[(len(times) - 1) // 2] if len(times) % 2 else 0.5 * (times[len(times) // 2 - 1] + times[len(times) // 2])
    done = [t for t in times if t != math.inf]
    iqr = ""
    if done:
        _, q25, q75, _ = report._median_iqr(done)     # as report.md gives them
        iqr = " (IQR of converged runs %s-%s)" % (format(int(q25), ","), format(int(q75), ","))
    return ("not reached" if med == math.inf else format(int(med), ",")) + iqr


def _point(frame):
    """A sensitivity point's runs: converged share, median, sample size."""
    return "%s, median %s (n=%d)" % (_share(frame), _median(frame).split(" (")[0], len(frame))


def _energy(frame):
    m, lo, hi = report.mean_interval(list(frame["energy_joules_total"]))
    if math.isnan(m):
        return "-"
    if math.isnan(lo):
        return format(int(round(m)), ",") + " J"
    value, half = _with_half(m, (hi - lo) / 2)
    return "%s J ± %s" % (value, half)


def _with_half(value, half, sign=""):
    """A value and its interval's half-width, both to the half-width's
    precision: whole at 10 and above, a tenth from 1, two significant
    digits below (a deterministic room's energies differ by hundredths of a
    joule from run to run); sign "+" gives the value's sign either way."""
    if half >= 9.95 or half == 0:
        decimals = 0
    elif half >= 0.995:
        decimals = 1
    else:
        decimals = min(4, 1 - math.floor(math.log10(half)))
        half = float("%.2g" % half)
    text = "%.*f" % (decimals, half) if half >= 0.0001 or half == 0 else "< 0.0001"
    return format(value, "%s,.%df" % (sign, decimals)), text


def _p(p):
    """A p value as the write-up states it: the rank test's normal
    approximation says nothing useful below 1e-10 (and underflows to 0 far
    below), so such values are given as a bound."""
    return "p < 1e-10" if p < 1e-10 else "p = %.2g" % p


def compare(a, b):
    """What the tests say of learner runs a against b (same condition):
    {"faster": True/False/None (no significant difference), "p", "below",
    "energy_diff": (mean a - mean b, half-width of its 95 % interval) or None}."""
    p, below = rank_test(_time_to_converge(a), _time_to_converge(b))
    faster = None if not p < SIGNIFICANT else below > 0.5
    ma, la, _ = report.mean_interval(list(a["energy_joules_total"]))
    mb, lb, _ = report.mean_interval(list(b["energy_joules_total"]))
    energy = None if math.isnan(la) or math.isnan(lb) else (ma - mb, math.hypot(ma - la, mb - lb))
    return {"faster": faster, "p": p, "below": below, "energy_diff": energy}


# --- the write-up ----------------------------------------------------------------------

def _phrase(c, a, b):
    ta, tb = learners.get(a).title, learners.get(b).title
    if c["faster"] is None:
        speed = "converges neither faster nor slower than %s (rank test %s)" % (tb, _p(c["p"]))
    else:
        speed = "converges %s than %s (%s; a %s run is the faster of a pair with probability %.2f)" % (
            "faster" if c["faster"] else "slower", tb, _p(c["p"]), ta, c["below"])
    if c["energy_diff"] is None:
        return speed + "; energy unknown"
    d, half = c["energy_diff"]
    verdict = "less" if d + half < 0 else "more" if d - half > 0 else "no clearly different"
    return speed + "; spends %s energy (%s ± %s J a run)" % ((verdict,) + _with_half(d, half, sign="+"))


def write(dirs, doc, figures_dir, side_runs=SIDE_RUNS, with_memory=True):
    """docs/results.md from the sweeps' directories, with each sweep's full
    report (report.write_report; the main one's memory table with_memory)
    under figures_dir/<sweep>/. Returns the files written."""
    tables = {name: _runs(d) for name, d in dirs.items()}   # every table is there before anything is written
    if "sensitivity" in dirs:
        sens = tables["sensitivity"]
        twice = [f for f, a, t in zip(sens["file"], sens["algorithm"], sens["defines"]) if _at_default(a, t)]
        if twice:
            raise ResultsError("%s holds %d run%s built at a learner's default value (%s, ...), which the main "
                               "sweep's runs stand for now: counting both would count those runs twice; move "
                               "them out of the directory" % (dirs["sensitivity"], len(twice),
                                                              "" if len(twice) == 1 else "s", twice[0]))
    main = tables["main"]
    base = default_point(main, side_runs)
    reused = "the main sweep's first %d seeds of Setting %s (the learners' default builds)" % (side_runs, SIDE_SETTING)
    written = []
    for name, d in dirs.items():
        written += report.write_report(d, os.path.join(figures_dir, name), with_memory=with_memory and name == "main",
                                       baseline=(base, reused) if name == "sensitivity" else None)
        # The runs behind the tables, which the next `lightgrid results` reuses where still current.
        table = os.path.join(figures_dir, name, experiment.TABLE)
        with open(os.path.join(d, experiment.TABLE), "rb") as f:
            paths.write_atomic(table, f.read())
        written.append(table)
        # A figure or table this write-up did not make is an older one's, of runs no longer there.
        for f in os.listdir(os.path.join(figures_dir, name)):
            path = os.path.join(figures_dir, name, f)
            if f.endswith(REPORT_FILES) and path not in written:
                os.remove(path)
    rel = os.path.relpath(figures_dir, os.path.dirname(os.path.abspath(doc)))
    sizes = main.groupby(["algorithm", "setting"]).size()
    out = ["# Results", "",
           "Part of the [README](../README.md). Made by `lightgrid results` (`make results`): the runs of the "
           "thesis's protocol in the simulator, the same nesC code as on the Mica2, ideal channel, "
           "%s iterations a run, convergence read on the greedy policy's evaluation phases (every %d iterations "
           "and at the end, %d iterations each; spec, Metrics). Every share carries its Wilson 95 %% interval "
           "and every figure its sample size. The full tables and figures of each sweep are in "
           "[main](%s/main/report.md), [rho](%s/rho/report.md) and [sensitivity](%s/sensitivity/report.md)."
           % (format(ITERATIONS, ","), experiment.EVALUATE_EVERY, experiment.EVALUATE_STEPS, rel, rel, rel), ""]
    if sizes.min() < MAIN_RUNS:
        held = format(sizes.min(), ",") if sizes.min() == sizes.max() else "%s to %s" % (
            format(sizes.min(), ","), format(sizes.max(), ","))
        out += ["**Sample size.** These tables hold %s runs per learner and setting, not the protocol's "
                "%s: `lightgrid results` at its defaults adds the missing seeds to the same directories, "
                "reusing every run already made." % (held, format(MAIN_RUNS, ",")), ""]
    out += ["## Every learner, deterministic Settings 1-4", "",
            "Runs converged by the end; iterations to converge, the median over all runs (one that never "
            "converged counts as slower than any that did, so the median is 'not reached' when fewer than half "
            "converged) with the quartiles of the converged runs; the 5 motes' energy over the run "
            "(mean ± 95 % interval).", ""]
    order = sorted(main["algorithm"].unique(), key=learners.rank)
    settings = sorted(main["setting"].unique(), key=str)
    rows = []
    for a in order:
        for s in settings:
            f = main[(main["algorithm"] == a) & (main["setting"] == s)]
            if len(f):
                rows.append([learners.get(a).title, str(f["setting_name"].iloc[0]), format(len(f), ","), _share(f),
                             _median(f), _energy(f)])
    report._md_table_to(out, ["learner", "setting", "runs", "converged", "median iterations to converge", "energy"], rows)
    unknown = [learners.get(a).title for a in order if not learners.get(a).mica2]
    if unknown:
        out += ["%s: no Mica2 image (its tables do not fit), so its CPU's energy is unknown and no total is given."
                % ", ".join(unknown), ""]

    reach = []
    for s in settings:
        f = main[main["setting"] == s]
        groups = {"in every run": [], "in at least 95 % of runs": [], "in some runs": [], "never": []}
        for a in order:
            g = f[f["algorithm"] == a]
            if not len(g):
                continue
            share = g["converged"].mean()
            key = ("in every run" if share == 1 else "in at least 95 % of runs" if share >= 0.95 else
                   "in some runs" if share > 0 else "never")
            groups[key].append(learners.get(a).title + ("" if share in (0, 1) else " (%s)" % _share(g)))
        reach.append("- %s: %s." % (str(f["setting_name"].iloc[0]), "; ".join(
            "%s %s" % (", ".join(who), how) for how, who in groups.items() if who)))

    rho_rows = []
    if "rho" in dirs:
        rho = tables["rho"]
        for a in [x for x in order if x in RHO_LEARNERS]:
            cells = [learners.get(a).title]
            b = base[base["algorithm"] == a]
            cells.append(_share(b) + " (n=%d)" % len(b))
            for r in RHOS:
                f = rho[(rho["algorithm"] == a) & ((rho["rho"] - r).abs() < 1e-9)]
                cells.append(_share(f) + " (n=%d)" % len(f) if len(f) else "-")
            rho_rows.append(cells)
        out += ["## Convergence against rho, fully stochastic room, Setting %s" % SIDE_SETTING, "",
                "Runs converged by the end; rho 0 is the deterministic room (the main sweep's first seeds).", ""]
        report._md_table_to(out, ["learner", "rho 0"] + ["rho %g" % r for r in RHOS], rho_rows)

    sens_rows, sens_notes = [], []
    if "sensitivity" in dirs:
        import pandas
        sens = pandas.concat([tables["sensitivity"], base], ignore_index=True)
        for study, title, names, label, values in report.STUDIES:
            for a in order:
                g = _at(sens[sens["algorithm"] == a], study, names)
                if not (g["defines"] != "").any():          # the default point alone is no study
                    continue
                cells = [title, learners.get(a).title]
                for v in values.split(","):
                    cells.append("%s: %s" % (label(int(v)), _point(_at(g, study, names, int(v)))))
                sens_rows.append(cells)
                default = learners.get(a).defaults.get(study)
                if default is not None and str(default) not in values.split(","):
                    # CQL's constant alpha (1/32): both columns are away from its default.
                    sens_notes.append("%s, %s: its default build's value is %s, in neither column; there %s." % (
                        learners.get(a).title, title, label(default), _point(_at(g, study, names, default))))
        out += ["## Sensitivity, Setting %s, deterministic room" % SIDE_SETTING, "",
                "One parameter changed at a time from the learners' defaults; runs converged and median "
                "iterations to converge at each value. A learner's default value is its default build, so its "
                "runs there are %s." % reused, ""]
        report._md_table_to(out, ["parameter", "learner", "first value", "second value"], sens_rows)
        if sens_notes:
            out += sens_notes + [""]

    out += ["## What the numbers say", "", "Who reaches the optimum (converged by the end), by setting:", ""] + \
        reach + [""]
    dvf, others = CLAIM
    out += ["The thesis's claim, DVF against %s in convergence speed and energy (rank test on the iterations "
            "to converge, significant below p = %g; energy as the difference of means):"
            % (", ".join(learners.get(o).title for o in others), SIGNIFICANT), ""]
    wins = 0
    tried = 0
    for s in settings:
        f = main[main["setting"] == s]
        d = f[f["algorithm"] == dvf]
        if not len(d):
            continue
        for o in others:
            g = f[f["algorithm"] == o]
            if not len(g):
                continue
            c = compare(d, g)
            tried += 1
            wins += bool(c["faster"]) and c["energy_diff"] is not None and sum(c["energy_diff"]) < 0
            out.append("- %s: DVF %s." % (str(f["setting_name"].iloc[0]), _phrase(c, dvf, o)))
    out += ["", "DVF is both significantly faster and cheaper in %d of these %d comparisons on the default "
            "parameters." % (wins, tried), ""]
    if "sensitivity" in dirs:
        lines = []
        for study, title, names, label, values in report.STUDIES:
            for v in values.split(","):
                d = _at(sens[sens["algorithm"] == dvf], study, names, int(v))
                for o in others:
                    g = _at(sens[sens["algorithm"] == o], study, names, int(v))
                    # The default builds' comparison is the one above, on the main sweep's runs.
                    if len(d) and len(g) and ((d["defines"] != "").any() or (g["defines"] != "").any()):
                        lines.append("- %s %s: DVF %s." % (title, label(int(v)), _phrase(compare(d, g), dvf, o)))
        if lines:
            out += ["And at the sensitivity study's other values (Setting %s, %d runs a point):"
                    % (SIDE_SETTING, side_runs), ""] + lines + [""]
    os.makedirs(os.path.dirname(os.path.abspath(doc)), exist_ok=True)
    with open(doc, "w") as fh:
        fh.write("\n".join(out))
    return [doc] + written
