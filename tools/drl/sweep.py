"""lightgrid sweep: a grid of light-grid runs (learners x settings x
environments x rho x values of the learners' -D parameters x seeds) on Dask
distributed, a local cluster of worker processes by default or a real one
(--scheduler tcp://HOST:8786, workers started with `dask worker`).

Each configuration (learner, setting, -D values) is built and hashed once,
on this machine (experiment.prepare); the runs go to the workers with their
build: the simapp's path when the workers share this machine's files (found
out by a probe file each worker is asked to read), else the bytes of the
simapp, the handler table, the setting file and the serial decoders, which a
worker keeps in a directory of its own per build hash. A worker runs
experiment.run, the function `lightgrid run` runs, and sends the result
back; this process writes the result files (the same files, named and cached
the same way, current only with the same build hash) and, at the end, the
summaries and runs.parquet. A finished run's file is written as it arrives,
so an interrupted sweep loses nothing and the same command resumes.

A remote worker needs the project's Python tools (a checkout of the same
version, PYTHONPATH=tools, requirements.txt installed); it needs no
toolchain and no build."""

import itertools
import logging
import os
import re
import sys
import tempfile
import time
import uuid

from . import experiment, learners, paths, runner

# Sizes of a sweep: runs (seeds) per grid point and iterations per run.
PRESETS = {
    "thesis": {"runs": 2000, "iterations": 60000},    # the thesis's protocol
    "quick": {"runs": 20, "iterations": 10000},
    "ci": {"runs": 2, "iterations": 300},
}
VALUE = re.compile(r"^-?(0[xX][0-9a-fA-F]+|[0-9]+)[uUlL]*$")


class SweepError(RuntimeError):
    pass


def parameters(algorithm, setting="2"):
    """The -D parameters a learner takes, {NAME: default}: each `#ifndef NAME`
    / `#define NAME value` pair in the files its build reads
    (experiment.read_files of its build for `setting`, from its own
    directory and the application's; header guards, defined to nothing, are
    not parameters)."""
    sim_dir = experiment.build(algorithm, setting)
    seeds = [os.path.relpath(os.path.join(d, f), paths.ROOT)
             for d in (os.path.join(paths.ROOT, "lib", "drl", algorithm), experiment.APP_DIR)
             for f in os.listdir(d) if f.endswith((".nc", ".h"))]
    out = {}
    for rel in experiment.read_files(algorithm, sim_dir, seeds):
        if rel.startswith("lib" + os.sep) or rel.startswith(os.path.join("apps", "LightGrid")):
            with open(os.path.join(paths.ROOT, rel), errors="replace") as f:
                for name, default in learners.GUARDED_DEFINE.findall(f.read()):
                    out.setdefault(name, default)
    return out


def parse_param(text):
    """--param NAME=V1,V2,...: (NAME, [values])."""
    name, sep, values = text.partition("=")
    name = name.strip()
    items = [v.strip() for v in values.split(",") if v.strip()]
    if not sep or not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name) or not items:
        raise SweepError("--param %s: not NAME=VALUE[,VALUE...] (e.g. DRL_GAMMA16=32768,58982)" % text)
    for v in items:
        if not VALUE.match(v):
            raise SweepError("--param %s: value '%s' is not a whole number (the learners' parameters are "
                             "integer constants)" % (text, v))
    return name, items


def check_params(params, algorithms, setting="2"):
    """The parameters, each value spelt with its default's integer suffix
    (DRL_GAMMA16=58982 becomes 58982U, as the default 32768U: the same type
    on the Mica2's 16-bit int as in the simulator); SweepError for a
    parameter a chosen learner does not take."""
    out = []
    for name, values in params:
        for a in algorithms:
            known = parameters(a, setting)
            if name not in known:
                raise SweepError("--param %s: %s takes no such parameter (it takes %s)"
                                 % (name, a, ", ".join(sorted(known))))
        default = parameters(algorithms[0], setting)[name]
        suffix = re.search(r"[uUlL]*$", default).group(0) if VALUE.match(default) else ""
        out.append((name, [v if re.search(r"[uUlL]$", v) else v + suffix for v in values]))
    return out


def grid(algorithms, settings, environments, rhos, params, runs, iterations, seed=1, **options):
    """The sweep's runs, grouped by grid point: [[params of each seed], ...]."""
    names = [n for n, _ in params]
    combos = list(itertools.product(*[values for _, values in params])) or [()]
    groups = []
    for a in algorithms:
        for s in settings:
            for env in environments:
                for rho in (rhos if env != "deterministic" else rhos[:1]):
                    for combo in combos:
                        defines = dict(zip(names, combo))
                        groups.append([experiment.params(a, s, env, rho, iterations, seed + k, defines=defines,
                                                         **options) for k in range(runs)])
    return groups


# --- the cluster ----------------------------------------------------------------------

def connect(scheduler=None, workers=None, timeout=10):
    """(client, cluster): a client of the scheduler at `scheduler`, or of a
    local cluster of `workers` worker processes (cluster None for a remote
    one). SweepError when the scheduler cannot be reached."""
    from dask.distributed import Client, LocalCluster
    if scheduler:
        try:
            client = Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError, ValueError) as e:
            raise SweepError("cannot reach the Dask scheduler at %s: %s" % (scheduler, str(e).splitlines()[0]
                                                                             if str(e) else type(e).__name__))
        try:
            client.wait_for_workers(1, timeout=timeout)
        except (OSError, TimeoutError) as e:
            client.close()
            raise SweepError("the Dask scheduler at %s has no worker after %g s (start them with `dask worker %s`)"
                             % (scheduler, timeout, scheduler))
        return client, None
    # Workers log at CRITICAL only: closing the cluster after a long sweep can
    # make a worker print a heartbeat CommClosedError traceback, noise once
    # every result is in; a run's own error comes back with its future.
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


def close(client, cluster):
    try:
        client.close()
    finally:
        if cluster is not None:
            cluster.close()


def _probe(path, token):
    try:
        with open(path) as f:
            return f.read() == token
    except OSError:
        return False


def shares_files(client):
    """Whether every worker reads this machine's files at the same paths."""
    os.makedirs(experiment.BUILD_STORE, exist_ok=True)
    token = uuid.uuid4().hex
    path = os.path.join(experiment.BUILD_STORE, ".probe-" + token)
    paths.write_atomic(path, token)
    try:
        answers = client.run(_probe, path, token)
    finally:
        os.unlink(path)
    return bool(answers) and all(answers.values())


def _read(path):
    with open(path, "rb") as f:
        return f.read()


def shipment(b):
    """What a worker without this machine's files needs to run a build: its
    bytes (simapp, handler table, setting file, the serial decoders'
    generated modules)."""
    decoders = []
    for cls in experiment.message_classes():
        # messages.load's module "mig_NAME_DIGEST" is build/mig/NAME_DIGEST.py
        filename = cls.__module__[len("mig_"):] + ".py"
        decoders.append((filename, cls.__name__, _read(os.path.join(paths.BUILD, "mig", filename))))
    return {"hash": b["hash"], "simapp": _read(b["simapp"]),
            "charges": (os.path.basename(b["charges"]), _read(b["charges"])) if b["charges"] else None,
            "setting": (os.path.basename(b["setting_file"]), _read(b["setting_file"])),
            "decoders": decoders, "cpu_energy": b["cpu_energy"]}


_local = {}


def local_build(shipped):
    """On a worker: a shipped build written into a directory of the worker's
    own (once per build hash and process) and its decoders loaded; what
    experiment.run takes as `prepared`."""
    import importlib.util
    h = shipped["hash"]
    if h not in _local:
        d = os.path.join(tempfile.gettempdir(), "lightgrid-worker-%d" % os.getuid(), h)
        os.makedirs(d, exist_ok=True)
        simapp = os.path.join(d, "simapp")
        if not os.path.isfile(simapp):
            experiment.install_executable(shipped["simapp"], simapp)
        files = {}
        for key in ("charges", "setting"):
            if shipped[key]:
                name, data = shipped[key]
                files[key] = os.path.join(d, name)
                paths.write_atomic(files[key], data)
        decoders = []
        for filename, cls_name, data in shipped["decoders"]:
            path = os.path.join(d, filename)
            paths.write_atomic(path, data)
            spec = importlib.util.spec_from_file_location("shipped_" + filename[:-3], path)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            decoders.append(getattr(module, cls_name))
        _local[h] = {"hash": h, "simapp": simapp, "charges": files.get("charges"),
                     "setting_file": files["setting"], "cpu_energy": shipped["cpu_energy"],
                     "decoders": tuple(decoders)}
    return _local[h]


def work(p, build):
    """A worker's task: the run p with its build (a prepared dict of paths,
    or a shipment); its result."""
    b = local_build(build) if "simapp" in build and isinstance(build["simapp"], bytes) else build
    return experiment.run(p, prepared=b)


# --- a sweep ----------------------------------------------------------------------------

def run_sweep(runs, out_dir, client, force=False, progress=False, stats=None, ship="auto", out=sys.stderr,
              prepared=None):
    """Every run of `runs` (experiment.params dicts) on the client's
    cluster, its result file written into out_dir as it comes back; compact
    results (experiment.compact) by run name. Builds are made and hashed here, once per configuration
    (runner.plan; `prepared` holds those the caller has made already), and
    current result files are read back, not rerun. ship:
    "auto" (paths if the workers share this machine's files, bytes if not),
    "paths" or "bytes". With stats, a dict: reused, rerun, new, shipped."""
    from dask.distributed import as_completed
    results, todo, counts = runner.plan(runs, out_dir, force, prepared)
    if stats is not None:
        stats.update(counts)
    if not todo:
        return results
    experiment.message_classes()       # generated here, before any worker looks for them
    if ship == "auto":
        ship = "paths" if shares_files(client) else "bytes"
    if stats is not None:
        stats["shipped"] = ship
    builds = {}
    for _, _, _, b in todo:
        if b["hash"] not in builds:
            # A build's bytes go to every worker once, not with each run.
            # (In a list: scatter takes a dict for {key: data}.)
            builds[b["hash"]] = b if ship == "paths" else client.scatter([shipment(b)], broadcast=True,
                                                                          hash=False)[0]
    bar = runner.Progress(len(todo), progress, out=out,
                          note="; %d reused, %d rerun over stale results" % (counts["reused"], counts["rerun"]))
    futures = {}
    for name, path, p, b in todo:
        futures[client.submit(work, p, builds[b["hash"]], key="run-%s-%s" % (name, uuid.uuid4().hex[:8]),
                              pure=False)] = (name, path)
    done = 0
    try:
        for f in as_completed(futures):
            name, path = futures[f]
            try:
                r = f.result()
            except experiment.ExperimentError:
                raise
            except Exception as e:                # the run's own error, raised on the worker
                raise SweepError("%s: %s" % (name, str(e).strip().splitlines()[0] if str(e).strip()
                                             else type(e).__name__))
            experiment.write_result(r, path)
            results[name] = experiment.compact(r)
            done += 1
            bar.update(name)
    except KeyboardInterrupt:
        client.cancel(list(futures))
        raise runner.Interrupted(done + len(runs) - len(todo), len(runs))
    except BaseException:
        client.cancel(list(futures))
        raise
    return results


def clock_rate(done, seconds):
    return done / seconds if seconds > 0 else float("inf")


# --- bench sweep -----------------------------------------------------------------------

def bench(out=print, runs=24, iterations=60000, overhead_runs=30):
    """runs per second of a small grid (il on Setting 2, `runs` seeds of
    `iterations`) with 1 and 2 local workers, and what Dask adds per run
    against calling the run function directly (runs of 100 iterations, so
    the overhead is not lost in the simulation's own time)."""
    b = experiment.prepare("il", "2")
    experiment.message_classes()
    small = [experiment.params("il", "2", iterations=100, seed=1 + k) for k in range(overhead_runs)]
    start = time.perf_counter()
    for p in small:
        experiment.run(p, prepared=b)
    direct = (time.perf_counter() - start) / len(small)
    out("sweep_direct_run_seconds_100_iterations: %.4f" % direct)
    grid_runs = [experiment.params("il", "2", iterations=iterations, seed=1 + k) for k in range(runs)]
    for workers in (1, 2):
        client, cluster = connect(workers=workers)
        try:
            client.wait_for_workers(workers)
            # Warm up each worker (imports, the decoders) before timing.
            client.gather([client.submit(work, p, b, pure=False) for p in small[:2 * workers]])
            if workers == 1:
                start = time.perf_counter()
                client.gather([client.submit(work, p, b, pure=False) for p in small])
                via = (time.perf_counter() - start) / len(small)
                out("sweep_dask_run_seconds_100_iterations: %.4f" % via)
                out("sweep_dask_overhead_ms_per_run: %.1f" % (1000 * (via - direct)))
            start = time.perf_counter()
            client.gather([client.submit(work, p, b, pure=False) for p in grid_runs])
            wall = time.perf_counter() - start
            out("sweep_%d_worker%s_runs_per_second: %.2f" % (workers, "s" if workers > 1 else "",
                                                                 clock_rate(len(grid_runs), wall)))
        finally:
            close(client, cluster)
    out("figures: %d runs of il on Setting 2 (%d iterations) per worker count; overhead from %d runs of 100 "
        "iterations, one worker against direct calls" % (runs, iterations, overhead_runs))
