"""The tools never lose a result and never misread their input (issue 12's
F2, F3 and F5): over-long lines are refused, not split; seeds are exact;
bad output paths fail before any run; two sweeps share a directory; Ctrl-C
says how far a sweep got; a setting whose rewards would overflow the
learners' fixed point is refused when it is built."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT, one_error_line, radio_counter_simapp, run
from mica2_helpers import run_make

LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")
SETTING2 = os.path.join(ROOT, "lib", "lightgrid", "settings", "setting2.conf")


simapp = radio_counter_simapp


def test_an_over_long_scenario_line_is_refused_not_split(sim_app, tmp_path):
    # Split at 1,023 characters, the comment's tail would set --motes 3.
    scenario = tmp_path / "s.txt"
    scenario.write_text("seconds 1\n# " + "x" * 1021 + "motes 3\n")
    one_error_line(run([simapp(sim_app), "--scenario", str(scenario)]), str(scenario), "line 2", "longer than")
    scenario.write_text("seconds 1\n# " + "x" * 1019 + "\nmotes 3\n")      # a line of 1,022 is fine
    done = run([simapp(sim_app), "--scenario", str(scenario)])
    assert done.returncode == 0 and "motes: 3" in done.stdout


def test_an_over_long_topology_line_is_refused_not_split(sim_app, tmp_path):
    # Split at 511 characters, the comment's tail would add the link 0 -> 1.
    topo = tmp_path / "topo.txt"
    topo.write_text("gain 1 0 -50\n# " + "x" * 509 + "gain 0 1 -50\n")
    one_error_line(run([simapp(sim_app), "--motes", "2", "--topology", str(topo)]), str(topo) + ":2:",
                   "longer than 510 characters")
    topo.write_text("gain 1 0 -50\n# " + "x" * 506 + "\n")                # a line of 509 is fine
    assert run([simapp(sim_app), "--motes", "2", "--topology", str(topo)]).returncode == 0
    topo.write_text("gain 1 0 -50\ngain 1 1 -50\n")
    one_error_line(run([simapp(sim_app), "--motes", "2", "--topology", str(topo)]), str(topo) + ":2:",
                   "a link from mote 1 to itself")


def test_an_over_long_game_line_is_refused_not_split(tmp_path):
    assert run_make(["-s", "-C", os.path.join(ROOT, "lib", "games")]).returncode == 0
    game = tmp_path / "g.game"
    base = open(os.path.join(ROOT, "lib", "games", "climbing.game")).read()
    game.write_text(base + "# " + "x" * 253 + "payoff.00 = 99\n")
    done = run([os.path.join(ROOT, "lib", "games", "build", "game-gen"), str(game)])
    assert done.returncode != 0
    assert "g.game:" in done.stderr and "longer than 254 characters" in done.stderr


def test_seeds_are_exact_above_2_to_the_53(sim_app):
    hashes = []
    for seed in (2 ** 53, 2 ** 53 + 1):
        done = run([simapp(sim_app), "--motes", "5", "--seconds", "5", "--seed", str(seed)])
        assert done.returncode == 0, done.stderr
        assert "seed: %d" % seed in done.stdout
        hashes.append([l for l in done.stdout.splitlines() if l.startswith("trace_hash:")][0])
    assert hashes[0] != hashes[1]
    for bad in ("18446744073709551616", "1e3", "-1", "7x"):
        one_error_line(run([simapp(sim_app), "--seed", bad]), "--seed", bad)


def test_a_results_path_that_cannot_hold_results_fails_before_any_run(tmp_path):
    a_file = tmp_path / "results"
    a_file.write_text("not a directory")
    start = time.monotonic()
    one_error_line(run([LIGHTGRID, "run", "-n", "100", "--runs", "1", "-o", str(a_file)]),
                   "--out", str(a_file), "is a file")
    one_error_line(run([LIGHTGRID, "run", "-n", "100", "--runs", "1", "-o", str(a_file / "sub")]),
                   "--out", "cannot write there")
    assert time.monotonic() - start < 10          # refused before building or running anything
    assert a_file.read_text() == "not a directory"


def test_dump_into_a_missing_directory_is_one_line_and_a_pipe_closed_early_is_quiet(sim_app, tmp_path):
    capture = tmp_path / "c.bin"
    done = run([simapp(sim_app), "--motes", "2", "--seconds", "30", "--serial-dir", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    os.replace(tmp_path / "mote-0.bin", capture)
    one_error_line(run([LIGHTGRID, "dump", str(capture), "-o", str(tmp_path / "no" / "out.csv")]),
                   "cannot write", "out.csv")
    piped = subprocess.run("%s dump %s | head -1" % (LIGHTGRID, capture), shell=True,
                           capture_output=True, text=True)
    assert piped.stdout.count("\n") == 1 and piped.stderr == ""


def sweep(out, extra=()):
    return [LIGHTGRID, "run", "-a", "il", "-s", "2", "-n", "2000", "--runs", "3", "--no-energy", "-q",
            "--json", "-j", "1", "-o", str(out)] + list(extra)


def test_two_sweeps_into_one_directory_both_finish_with_the_same_results(tmp_path):
    procs = [subprocess.Popen(sweep(tmp_path), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    outs = [p.communicate(timeout=600) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, err
    a, b = (json.loads(out) for out, _ in outs)
    assert a == b
    names = sorted(os.listdir(tmp_path))
    assert not [n for n in names if n.endswith(".tmp")], names
    assert len([n for n in names if n.startswith("il-") and n.endswith(".json")]) == 3


def test_ctrl_c_says_how_many_runs_finished_and_a_rerun_resumes(tmp_path):
    cmd = sweep(tmp_path, ["--seed", "101"])
    cmd[cmd.index("3")] = "200"              # --runs 200: far more than finish before the interrupt
    cmd[cmd.index("2000")] = "60000"
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 300
    while not [n for n in os.listdir(tmp_path) if n.startswith("il-") and n.endswith(".json")]:
        assert p.poll() is None and time.monotonic() < deadline
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGINT)          # as a terminal's Ctrl-C: the simulators get it too
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130
    lines = [l for l in err.splitlines() if l.strip()]
    assert len(lines) == 1 and "interrupted" in lines[0] and "the same command resumes" in lines[0], err
    done, total = [int(w) for w in lines[0].split(":")[2].split()[:3:2]]
    files = [n for n in os.listdir(tmp_path) if n.startswith("il-") and n.endswith(".json")]
    assert total == 200 and 1 <= done == len(files) < 200
    assert not [n for n in os.listdir(tmp_path) if n.endswith(".tmp")]
    for n in files:                           # every file it kept is whole
        json.load(open(os.path.join(tmp_path, n)))
    # Run again, the finished runs are read back, not rerun.
    stamps = {n: os.stat(os.path.join(tmp_path, n)).st_mtime_ns for n in files}
    cmd[cmd.index("200")] = str(done)
    again = run(cmd)
    assert again.returncode == 0, again.stderr
    assert {n: os.stat(os.path.join(tmp_path, n)).st_mtime_ns for n in files} == stamps


def test_a_setting_whose_rewards_overflow_the_fixed_point_is_refused_at_build(tmp_path):
    big = tmp_path / "big.conf"
    big.write_text(open(SETTING2).read().replace("reward.lit_once = 60", "reward.lit_once = 300000"))
    done = run_make(["-s", "sim", "DRL=il", "SETTING=%s" % big], cwd=os.path.join(ROOT, "apps", "LightGrid"))
    assert done.returncode != 0
    assert "the global reward's maximum reaches 29996340" in done.stderr and "8388607" in done.stderr
    one_error_line(run([LIGHTGRID, "run", "-s", str(big), "-n", "100", "--runs", "1", "--no-energy",
                        "-o", str(tmp_path / "r")]), "big.conf", "fixed-point range")
