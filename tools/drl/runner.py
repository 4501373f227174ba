"""Running many light-grid runs: builds first, then the runs in parallel
processes (each simulation is its own simapp process), one result file per
run. A run whose result file is current (the same parameters and the same
build hash: experiment.cached) is not run again, so an interrupted sweep
resumes where it stopped; a stale one (another build's, after a learner or a
setting file was edited) is run again and replaced."""

import concurrent.futures
import os
import sys
import time

from . import experiment


class RunnerError(RuntimeError):
    pass


class Interrupted(Exception):
    """Ctrl-C during a sweep: `done` of `total` runs have their result files."""

    def __init__(self, done, total):
        super().__init__("%d of %d runs done" % (done, total))
        self.done, self.total = done, total


class Progress:
    """Runs done, runs a second and time left. On a terminal one line,
    rewritten as runs finish; into a log (stderr redirected, a sweep left
    running under nohup) a whole line every `every` seconds, so the log
    says how far a long sweep is without a line per run."""

    def __init__(self, total, enabled, out=sys.stderr, note="", every=60.0, now_fn=time.monotonic):
        self.total, self.enabled, self.out, self.note = total, enabled, out, note
        self.every, self.now = every, now_fn
        self.rewrite = enabled and hasattr(out, "isatty") and out.isatty()
        self.done = 0
        self.start = self.last = now_fn()

    def update(self, name):
        self.done += 1
        if not self.enabled:
            return
        now = self.now()
        if not self.rewrite and now - self.last < self.every and self.done < self.total:
            return
        self.last = now
        elapsed = now - self.start
        eta = elapsed / self.done * (self.total - self.done)
        line = "run %d/%d (%d%%)  %s  %.2f runs/s, elapsed %s, about %s left%s" % (
            self.done, self.total, 100 * self.done // self.total, name, self.done / max(elapsed, 1e-9),
            clock(elapsed), clock(eta), self.note)
        if self.rewrite:
            self.out.write("\r\033[K" + line + ("\n" if self.done == self.total else ""))
        else:
            self.out.write(line + "\n")
        self.out.flush()


def clock(seconds):
    s = int(round(seconds))
    return "%d:%02d:%02d" % (s // 3600, s // 60 % 60, s % 60) if s >= 3600 else "%d:%02d" % (s // 60, s % 60)


def plan(runs, out_dir, force=False, prepared=None):
    """Each configuration prepared once (experiment.prepare: built, hashed;
    or taken from `prepared`, {experiment.config_of key: build}, when the
    caller has just prepared it), and the runs sorted by what their result
    files hold. Returns (current, todo, counts): current, the compact
    results (experiment.compact) of the runs already done, by name; todo,
    [(name, path, params, build)] to run; counts, {"reused", "rerun",
    "new"}, where rerun counts the stale results (another build's or
    parameters') and, with force, the current ones too. A run whose result file is gone but whose
    row is in out_dir's runs.parquet is read from the row
    (experiment.cached), so a table alone, e.g. a copy of the one
    docs/results/ holds, is a cache of its own."""
    builds = dict(prepared or {})
    for p in runs:
        key = experiment.config_of(p)
        if key not in builds:
            builds[key] = experiment.prepare(*key)
    results, todo = {}, []
    counts = {"reused": 0, "rerun": 0, "new": 0}
    table = None      # the rows of runs whose files are gone, read at the first such run
    for p in runs:
        name = experiment.run_name(p)
        path = os.path.join(out_dir, name + ".json")
        b = builds[experiment.config_of(p)]
        if table is None and not os.path.exists(path):
            try:                                         # their rows stand in for them
                table = experiment.read_table(out_dir, wanted=lambda n: not os.path.exists(
                    os.path.join(out_dir, n)))
            except experiment.ExperimentError:
                table = {}                               # unreadable: the files alone say what is done
        state, done = experiment.cached(path, p, b["hash"], table)
        if state == "current" and not force:
            results[name] = experiment.compact(done)
            counts["reused"] += 1
        else:
            todo.append((name, path, p, b))
            counts["new" if state == "missing" else "rerun"] += 1
    return results, todo, counts


def describe(counts):
    """"3 runs: 1 reused, 1 rerun (stale), 1 new"."""
    total = sum(counts[k] for k in ("reused", "rerun", "new"))
    return "%d run%s: %d reused (current results), %d rerun (stale: another build or parameters), %d new" % (
        total, "" if total == 1 else "s", counts["reused"], counts["rerun"], counts["new"])


def run_one(item):
    """One planned run: run (experiment.run with its build) and written; (name, result)."""
    name, path, p, b = item
    r = experiment.run(p, prepared=b)
    experiment.write_result(r, path)
    return name, r


def run_all(runs, out_dir, jobs=1, force=False, progress=False, stats=None):
    """Compact results (experiment.compact: what the table and summaries
    take) by run name for every run (dicts of experiment.params). With
    stats, a dict, its "reused", "rerun" and "new" say how many runs were
    read back, run again over a stale result, and run for the first time."""
    results, todo, counts = plan(runs, out_dir, force)
    if stats is not None:
        stats.update(counts)
    if todo:
        experiment.message_classes()   # generates the decoders before threads share them
    bar = Progress(len(todo), progress and len(todo) > 0,
                   note="; %d reused, %d rerun over stale results" % (counts["reused"], counts["rerun"]))

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(run_one, item) for item in todo]
        try:
            for f in concurrent.futures.as_completed(futures):
                name, r = f.result()
                results[name] = experiment.compact(r)
                bar.update(name)
        except KeyboardInterrupt:
            for f in futures:
                f.cancel()
            # The runs already going end with the simulators Ctrl-C stopped too.
            concurrent.futures.wait(futures)
            raise Interrupted(sum(1 for f in futures if f.done() and not f.cancelled() and f.exception() is None)
                              + len(runs) - len(todo), len(runs))
        except BaseException:
            for f in futures:
                f.cancel()
            raise
    return results
