"""lightgrid sweep (issue 11, item 2): a grid of runs on Dask distributed,
writing the files `lightgrid run` writes, cached the same way; its bad input
refused before any run; two sweeps sharing a results directory."""

import io
import json
import os
import socket
import subprocess
import sys
import time

import pytest
from conftest import ROOT, one_error_line, run

from drl import experiment, runner

LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")
DASK = os.path.join(ROOT, ".venv", "bin", "dask")


def sweep(out, *extra):
    return [LIGHTGRID, "sweep", "--preset", "ci", "--no-energy", "--workers", "1", "--json", "-o", str(out)] + \
        list(extra)


def files(d):
    return {n: (d / n).read_bytes() for n in sorted(os.listdir(d))}


def test_a_sweep_writes_the_files_lightgrid_run_writes_and_resumes(tmp_path):
    done = run(sweep(tmp_path / "sweep"))
    assert done.returncode == 0, done.stderr
    assert "2 runs: 0 reused (current results), 0 rerun (stale: another build or parameters), 2 new" in done.stderr
    again = run([LIGHTGRID, "run", "--runs", "2", "-n", "300", "--no-energy", "-q", "-o", str(tmp_path / "run")])
    assert again.returncode == 0, again.stderr
    a, b = files(tmp_path / "sweep"), files(tmp_path / "run")
    assert sorted(a) == sorted(b) == ["il-setting2-deterministic-ideal-seed1.json",
                                      "il-setting2-deterministic-ideal-seed2.json", "runs.parquet",
                                      "summary-il-setting2-deterministic-ideal.json"]
    assert a == b                                          # byte for byte, the table too
    summary = json.loads(done.stdout)
    assert (summary["runs"], summary["iterations"]) == (2, 300)
    # Run again, every result is current: read back, not rerun.
    stamps = {n: os.stat(tmp_path / "sweep" / n).st_mtime_ns for n in a if n.startswith("il-")}
    done = run(sweep(tmp_path / "sweep"))
    assert done.returncode == 0 and "2 runs: 2 reused" in done.stderr, done.stderr
    assert {n: os.stat(tmp_path / "sweep" / n).st_mtime_ns for n in stamps} == stamps


def test_a_grid_of_parameter_values_with_builds_shipped_as_bytes(tmp_path):
    done = run(sweep(tmp_path, "-a", "gr", "--param", "DRL_GAMMA16=32768,58982", "--ship", "bytes",
                     "--workers", "2"))
    assert done.returncode == 0, done.stderr
    assert "4 new, builds sent to the workers as bytes" in done.stderr
    summaries = json.loads(done.stdout)
    assert [(s["algorithm"], s["defines"]) for s in summaries] == [
        ("gr", "-DDRL_GAMMA16=32768U"), ("gr", "-DDRL_GAMMA16=58982U")]
    name = "gr-setting2-deterministic-ideal-DRL_GAMMA16=58982U-seed2.json"
    shipped = json.load(open(tmp_path / name))
    # The same result as the run function gives here, from the build it made.
    p = experiment.params("gr", "2", iterations=300, seed=2, defines={"DRL_GAMMA16": "58982U"})
    here = experiment.run(p, prepared=experiment.prepare("gr", "2", "-DDRL_GAMMA16=58982U"))
    assert shipped.pop("build_hash") and here.pop("build_hash")    # equal unless the tree changed meanwhile
    assert shipped == here
    # Gamma is in the build: another value, another build and another run.
    gr = [json.load(open(tmp_path / ("gr-setting2-deterministic-ideal-DRL_GAMMA16=%s-seed2.json" % v)))
          for v in ("32768U", "58982U")]
    assert gr[0]["build_hash"] != gr[1]["build_hash"] and gr[0]["motes"] != gr[1]["motes"]


def test_two_sweeps_into_one_directory_both_finish_with_the_same_results(tmp_path):
    cmd = sweep(tmp_path, "-q", "--runs", "3")
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, err
    a, b = (json.loads(out) for out, _ in outs)
    assert a == b
    names = sorted(os.listdir(tmp_path))
    assert not [n for n in names if n.endswith(".tmp")], names
    assert len([n for n in names if n.startswith("il-")]) == 3 and "runs.parquet" in names
    for n in names:
        if n.endswith(".json"):
            json.load(open(tmp_path / n))


@pytest.mark.parametrize("extra, words", [
    (["--param", "DRL_NO_SUCH=1"], ["--param DRL_NO_SUCH", "il takes no such parameter", "DRL_GAMMA16"]),
    (["-a", "il,fmq", "--param", "DRL_FMQ_C=5"], ["--param DRL_FMQ_C", "il takes no such parameter"]),
    (["--param", "DRL_GAMMA16=0.9"], ["'0.9' is not a whole number"]),
    (["--param", "DRL_GAMMA16"], ["not NAME=VALUE"]),
    (["--param", "ROOM_ACT_WINDOW_MS=5000"], ["il with -DROOM_ACT_WINDOW_MS=5000", "the build refuses it",
                                              "longer than the room's act window"]),
    (["--scheduler", "tcp://127.0.0.1:9", "--connect-timeout", "1"],
     ["cannot reach the Dask scheduler at tcp://127.0.0.1:9"]),
    (["--preset", "huge"], ["invalid choice: 'huge'"]),
])
def test_bad_input_is_one_line_exit_2_and_no_run(tmp_path, extra, words):
    out = tmp_path / "out"
    done = run(sweep(out, *extra))
    assert done.returncode == 2
    one_error_line(done, *words)
    assert not os.path.exists(out) or not os.listdir(out)


def test_a_results_path_that_is_a_file_or_unwritable_is_refused_first(tmp_path):
    a_file = tmp_path / "results"
    a_file.write_text("not a directory")
    one_error_line(run(sweep(a_file)), "--out", str(a_file), "is a file")
    one_error_line(run(sweep(a_file / "sub")), "--out", "cannot write there")
    assert a_file.read_text() == "not a directory"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_sweep_on_a_scheduler_with_dask_workers(tmp_path):
    port = free_port()
    address = "tcp://127.0.0.1:%d" % port
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "tools"))
    log = open(tmp_path / "dask.log", "w")
    procs = [subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=log, stderr=log, env=env)]
    try:
        procs.append(subprocess.Popen([DASK, "worker", address, "--nworkers", "1", "--nthreads", "1",
                                       "--no-dashboard", "--host", "127.0.0.1"], stdout=log, stderr=log, env=env,
                                      cwd=str(tmp_path)))
        done = run(sweep(tmp_path / "out", "--scheduler", address, "--connect-timeout", "30"))
        assert done.returncode == 0, done.stderr + open(tmp_path / "dask.log").read()
        assert "on %s, 1 worker" % address in done.stderr
        assert "builds sent to the workers as paths" in done.stderr     # the worker shares this machine's files
        assert len([n for n in os.listdir(tmp_path / "out") if n.startswith("il-")]) == 2
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
        log.close()


class _Log(io.StringIO):
    def isatty(self):
        return False


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_into_a_log_is_a_whole_line_a_minute_and_on_a_terminal_one_line_rewritten():
    t = [0.0]
    log = _Log()
    bar = runner.Progress(10, True, out=log, every=60.0, now_fn=lambda: t[0])
    for k in range(9):
        t[0] += 25.0                 # a run every 25 s: a line at 75, 150 and 225 s
        bar.update("run%d" % k)
    lines = log.getvalue().splitlines()
    assert [l.split()[1] for l in lines] == ["3/10", "6/10", "9/10"], lines
    assert "0.04 runs/s" in lines[0] and "about 2:55 left" in lines[0], lines[0]
    t[0] += 1.0
    bar.update("run9")               # the last run always says so
    assert log.getvalue().splitlines()[-1].startswith("run 10/10 (100%)  run9")
    assert "\r" not in log.getvalue()

    term = _Terminal()
    bar = runner.Progress(2, True, out=term, now_fn=lambda: t[0])
    bar.update("a")
    bar.update("b")
    assert term.getvalue().count("\r\033[K") == 2 and term.getvalue().endswith("\n")
    quiet = _Log()
    bar = runner.Progress(2, False, out=quiet, now_fn=lambda: t[0])
    bar.update("a")
    bar.update("b")
    assert quiet.getvalue() == ""
