"""Running many light-grid runs: builds first, then the runs in parallel
processes (each simulation is its own simapp process), one result file per
run. A run whose result file already exists for the same parameters is not
run again, so an interrupted sweep resumes where it stopped."""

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
    """One line on a terminal, rewritten as runs finish."""

    def __init__(self, total, enabled, out=sys.stderr):
        self.total, self.enabled, self.out = total, enabled, out
        self.done = 0
        self.start = time.monotonic()

    def update(self, name):
        self.done += 1
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        eta = elapsed / self.done * (self.total - self.done)
        line = "run %d/%d (%d%%)  %s  elapsed %s, about %s left" % (
            self.done, self.total, 100 * self.done // self.total, name, clock(elapsed), clock(eta))
        self.out.write("\r\033[K" + line)
        if self.done == self.total:
            self.out.write("\n")
        self.out.flush()


def clock(seconds):
    s = int(round(seconds))
    return "%d:%02d:%02d" % (s // 3600, s // 60 % 60, s % 60) if s >= 3600 else "%d:%02d" % (s // 60, s % 60)


def run_all(runs, out_dir, jobs=1, force=False, progress=False):
    """Results by run name for every run (dicts of experiment.params)."""
    results, todo = {}, []
    for p in runs:
        name = experiment.run_name(p)
        path = os.path.join(out_dir, name + ".json")
        done = None if force else experiment.read_result(path, p)
        if done is not None:
            results[name] = done
        else:
            todo.append((name, path, p))
    for name, path, p in todo:
        auth = p.get("auth", True)
        experiment.build(p["algorithm"], p["setting"], auth=auth)
        if p.get("energy"):
            experiment.cpu_charges(p["algorithm"], p["setting"], auth=auth)   # make mica2 handlers, once per image
    if todo:
        experiment.message_classes()   # generates the decoders before threads share them
    bar = Progress(len(todo), progress and len(todo) > 0)

    def one(item):
        name, path, p = item
        r = experiment.run(p)
        experiment.write_result(r, path)
        return name, r

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(one, item) for item in todo]
        try:
            for f in concurrent.futures.as_completed(futures):
                name, r = f.result()
                results[name] = r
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
