"""Evaluation phases (spec: lightgrid.md, Metrics): every E iterations and
after the last, K iterations of greedy play in the deterministic room, which
learn nothing and leave training as it was."""

import json
import os
import subprocess

import pytest

from conftest import ROOT, one_error_line
from drl import experiment, learners, simrun

LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")
SETTING2 = os.path.join(ROOT, "lib", "lightgrid", "settings", "setting2.conf")
# What training makes: none of it may move when phases are played between its iterations.
TRAINING = ("iterations", "converged_at", "final_greedy", "greedy_optimal_fraction", "performed_optimal_fraction",
            "mean_global_reward", "dark_fraction", "lit_once_fraction", "overlit_fraction", "lamp_energy",
            "room_beacons", "motes", "windows")


def room_run(learner, every, iterations=2000, steps=5, environment="deterministic"):
    sim_dir = experiment.build(learner, "2")
    return simrun.batch(sim_dir, setting=SETTING2, iterations=iterations, seed=3, channel="ideal",
                        environment=environment, window=500, evaluate_every=every or None,
                        evaluate_steps=steps if every else None)["room"]


@pytest.mark.parametrize("learner", learners.names())
def test_phases_leave_training_as_it_was(learner):
    plain, evaluated = room_run(learner, 0), room_run(learner, 500)
    assert {k: plain[k] for k in TRAINING} == {k: evaluated[k] for k in TRAINING}
    assert "evaluations" not in plain
    assert [e["iteration"] for e in evaluated["evaluations"]] == [500, 1000, 1500, 2000]
    assert evaluated["evaluation_iterations"] == 4 * 5
    # The mote's own count of training iterations is the room's.
    assert all(m["observations"] == 2000 for m in evaluated["motes"])


def test_a_stochastic_room_is_deterministic_in_a_phase_and_untouched_after_it():
    plain, evaluated = room_run("il", 0, environment="full"), room_run("il", 400, environment="full")
    assert {k: plain[k] for k in TRAINING} == {k: evaluated[k] for k in TRAINING}


def test_the_last_phase_follows_the_last_iteration_and_convergence_reads_the_points():
    r = room_run("il", 500, iterations=1200, steps=3)
    points = r["evaluations"]
    assert [e["iteration"] for e in points] == [500, 1000, 1200]
    assert r["evaluation_iterations"] == 3 * 3 and r["evaluation_steps"] == 3
    assert r["final_evaluation"] == points[-1]["joint"]
    optimal = [e["optimal"] for e in points]
    assert r["evaluation_optimal_points"] == sum(optimal)
    if not optimal[-1]:
        assert r["evaluated_converged_at"] == -1
    else:
        first = min(i for i in range(len(points)) if all(optimal[i:]))
        assert r["evaluated_converged_at"] == points[first]["iteration"]
    for e in points:
        assert (e["joint"] in r["optimal_joint_actions"]) == bool(e["optimal"])


def test_il_on_setting_2_is_optimal_at_every_point():
    # IL reaches Setting 2's optimum within about 400 iterations in every run.
    r = room_run("il", 500, iterations=3000)
    assert all(e["optimal"] for e in r["evaluations"])
    assert r["evaluated_converged_at"] == 500


def test_run_summary_says_which_criterion_and_keeps_the_online_one(tmp_path):
    # The phases are on by default (the spec's every 500 iterations, 5 steps).
    done = subprocess.run([LIGHTGRID, "run", "-a", "il", "-s", "2", "--runs", "2", "-n", "1500", "--quiet",
                           "--json", "--out", str(tmp_path)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    s = json.loads(done.stdout)
    s = s[0] if isinstance(s, list) else s
    assert s["evaluate_every"] == 500 and s["evaluate_steps"] == 5
    for key in ("converged_fraction", "median_convergence_iteration", "online_converged_fraction",
                "greedy_optimal_share"):
        assert key in s
    assert 0 <= s["greedy_optimal_share"] <= 1
    names = sorted(os.listdir(tmp_path))
    assert "il-setting2-deterministic-ideal-seed1.json" in names
    r = json.load(open(tmp_path / "il-setting2-deterministic-ideal-seed1.json"))
    assert r["convergence_iteration"] in (500, 1000, 1500, None)
    assert "online_convergence_iteration" in r
    # Without phases, the online criterion, under names of their own.
    done = subprocess.run([LIGHTGRID, "run", "-a", "il", "-s", "2", "--runs", "1", "-n", "1500", "--quiet",
                           "--json", "--evaluate-every", "0", "--out", str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    s = json.loads(done.stdout)
    assert s["evaluate_every"] == 0 and s["converged_fraction"] == s["online_converged_fraction"]
    assert os.path.isfile(tmp_path / "il-setting2-deterministic-ideal-online-seed1.json")


@pytest.mark.parametrize("args, words", [
    (["--evaluate-every", "-5"], ["--evaluate-every -5"]),
    (["--evaluate-every", "500", "--evaluate-steps", "0"], ["--evaluate-steps 0", "1 to 255"]),
])
def test_bad_phases_are_one_line_and_exit_2(tmp_path, args, words):
    done = subprocess.run([LIGHTGRID, "run", "-a", "il", "-n", "100", "--out", str(tmp_path)] + args,
                          capture_output=True, text=True)
    assert done.returncode == 2
    one_error_line(done, *words)


def test_simapp_refuses_phases_without_a_room():
    sim_dir = experiment.build("il", "2")
    done = subprocess.run([os.path.join(sim_dir, "simapp"), "--evaluate-every", "500"],
                          capture_output=True, text=True)
    one_error_line(done, "--evaluate-every needs --setting")
    done = subprocess.run([os.path.join(sim_dir, "simapp"), "--setting", SETTING2, "--evaluate-every", "5",
                           "--evaluate-steps", "0"], capture_output=True, text=True)
    one_error_line(done, "--evaluate-steps")


def test_a_sweep_plays_the_phases_too(tmp_path):
    done = subprocess.run([LIGHTGRID, "sweep", "--preset", "ci", "-a", "il", "-s", "2", "--runs", "1", "-n", "1000",
                           "--evaluate-every", "500", "--quiet", "-j", "1", "--out", str(tmp_path)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    r = json.load(open(tmp_path / "il-setting2-deterministic-ideal-seed1.json"))
    assert r["evaluate_every"] == 500 and r["convergence_iteration"] in (500, 1000, None)


# A phase's step plays, of a learner's messages, those that choose the greedy
# joint action: CQL its variable elimination, without the deltas of the update;
# the centralized learner its reports and the sink's joint action.
PHASE_KINDS = {"cql": ("ve_up", "ve_down"), "central": ("report", "joint"), "il": ()}


@pytest.mark.parametrize("learner", sorted(PHASE_KINDS))
def test_phases_messages_are_counted_apart_from_training(learner):
    from test_learners import documented, kind_names
    iterations, every, steps = 1000, 500, 5
    runs = {e: experiment.run(experiment.params(learner, "2", iterations=iterations, seed=4, channel="ideal",
                                                evaluate_every=e, evaluate_steps=steps)) for e in (0, every)}
    plain, phased = runs[0], runs[every]
    # Training's counts are the run without phases', as documented (tests/test_learners.py).
    expected = documented(learner, "2", experiment.build(learner, "2"))
    assert phased["messages"] == plain["messages"]
    assert phased["messages"]["per_iteration"] == sum(expected.values())
    assert plain["final_evaluation_optimal"] is None and "evaluation_messages" not in plain
    assert isinstance(phased["final_evaluation_optimal"], bool)
    if learner == "il":
        assert phased["final_evaluation_optimal"]     # IL is optimal at every point on Setting 2
    for a, b in zip(plain["motes"], phased["motes"]):
        assert a["traffic"] == b["traffic"] and a["room_traffic"] == b["room_traffic"]
    # A phase's: its steps times the kinds that choose the greedy action.
    played = 2 * steps
    e = phased["evaluation_messages"]
    assert e["iterations"] == played
    names = kind_names(learner)
    sent = {names[k["kind"]]: k["sent"] for k in e["by_kind"] if k["sent"]}
    assert sent == {k: expected[k] * played for k in PHASE_KINDS[learner]}
    assert e["sent"] == sum(sent.values()) and e["per_iteration"] == e["sent"] / played
    if learner == "il":
        assert e["sent"] == 0
    else:
        assert e["sent"] > 0 and e["bytes_sent"] > 0
        # Heard by the other motes (but at the very end, by a mote whose radio is off).
        motes = len(phased["motes"])
        assert 0 < sum(k["received"] for k in e["by_kind"]) <= (motes - 1) * e["sent"]
    for m in phased["motes"]:
        # The simulator's room tells each step: its starts are the phases' beacons.
        assert m["evaluation_room_traffic"]["beacon"]["received"] == played
        assert m["room_traffic"]["beacon"]["received"] == iterations
