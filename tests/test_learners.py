"""Every learner in the light grid: the messages per iteration its header
documents, on an ideal channel; under 20% link loss it neither crashes nor
stalls, and its counters say what was lost."""

import os
import re

import pytest

from conftest import ROOT
from drl import experiment, learners, room

LEARNERS = learners.names()
SETTING = "2"


def ve_plan(sim_dir):
    """The CQL plan of the build (its generated VePlan.h), as lists by agent."""
    text = open(os.path.join(os.path.dirname(sim_dir), "gen", "VePlan.h")).read()
    def field(name):
        m = re.search(r"#define DRL_VE_%s \{([^}]*)\}" % name, text)
        return [int(x, 0) for x in m.group(1).split(",")]
    return field("SCOPE"), field("RECIPIENT")


def documented(learner, setting, sim_dir):
    """Messages per iteration by kind, as each learner's LearnerConfig.h
    declares them (DRL_MESSAGES), counted on the setting."""
    s = room.load_setting(experiment.setting_file(setting))
    n = s.motes
    def count(what):
        if what == "motes":
            return n
        if what == "linked":
            return sum(1 for i in range(n) if s.neighbours(i))
        if what == "others":
            return n - 1
        if what == "one":
            return 1
        scope, recipient = ve_plan(sim_dir)
        if what == "ve_senders":
            return sum(1 for r in recipient if r != 0xFF)
        if what == "ve_scoped":
            return sum(1 for i in range(n) if any(scope[j] >> i & 1 for j in range(n) if j != i))
        raise AssertionError("a count learners.COUNTS has and this oracle does not: %s" % what)
    return {kind: count(what) for kind, what in learners.get(learner).messages.items()}


def kind_names(learner):
    """Kind number -> name (the learner's DRL_KIND_<NAME> defines)."""
    return learners.get(learner).kinds


# Setting 2's graph has two lone motes and a path; Setting 4's is a wheel,
# whose VE messages span three motes (the largest tables).
@pytest.mark.parametrize("setting", ["2", "4"])
@pytest.mark.parametrize("learner", LEARNERS)
def test_messages_per_iteration_are_as_documented(learner, setting):
    iterations = 1000
    r = experiment.run(experiment.params(learner, setting, iterations=iterations, seed=4, channel="ideal"))
    sim_dir = experiment.build(learner, setting)
    expected = documented(learner, setting, sim_dir)
    names = kind_names(learner)
    sent = {names[k["kind"]]: k["sent"] for k in r["messages"]["by_kind"]}
    assert {k: v for k, v in sent.items() if v} == {k: v * iterations for k, v in expected.items() if v}
    assert r["messages"]["per_iteration"] == sum(expected.values())
    for k in r["messages"]["by_kind"]:
        assert k["missed"] == k["late"] == k["duplicate"] == 0, k
    assert all(m["final_report"]["overruns"] == 0 for m in r["motes"])


@pytest.fixture(scope="module")
def lossy_runs():
    return {a: experiment.run(experiment.params(a, SETTING, iterations=1500, seed=9, channel="radio", loss=0.2))
            for a in LEARNERS}


@pytest.mark.slow
@pytest.mark.parametrize("learner", LEARNERS)
def test_twenty_percent_loss_neither_crashes_nor_stalls(lossy_runs, learner):
    r = lossy_runs[learner]
    assert r["iterations_run"] == 1500
    for m in r["motes"]:
        # A mote still busy when its next iteration is due skips it (an
        # overrun); it must neither stop nor fall far behind.
        assert m["final_report"]["iteration"] == m["room"]["observations"]
        assert m["room"]["observations"] + m["final_report"]["overruns"] >= 1500
        assert m["room"]["observations"] >= 0.95 * 1500, m
        assert m["final_report"]["flags"] & 2
    lost = sum(m["radio"]["rx_lost"] for m in r["motes"])
    missed = sum(k["missed"] for k in r["messages"]["by_kind"])
    if documented(learner, SETTING, experiment.build(learner, SETTING)):
        assert lost > 0 and missed > 0, (lost, missed)
    else:
        assert missed == 0


@pytest.mark.slow
@pytest.mark.parametrize("learner", ["gr", "optdrl", "fmq"])
def test_a_lost_reward_is_counted_as_missed(lossy_runs, learner):
    # Everyone waits for everyone's reward, so every reward frame a mote's
    # radio did not deliver (lost on the link, collided at it, or arriving
    # while it sent) is one the mote missed: all rewards go out at once, and
    # CSMA's turnaround lets some of them collide.
    r = lossy_runs[learner]
    undelivered = sum(m["radio"]["rx_lost"] + m["radio"]["rx_collided"] + m["radio"]["rx_missed"]
                      for m in r["motes"])
    missed = sum(k["missed"] for k in r["messages"]["by_kind"])
    assert missed == undelivered
    assert sum(m["radio"]["rx_collided"] for m in r["motes"]) > 0


def _avr_preprocess(learner, setting):
    sim_dir = experiment.build(learner, setting)
    gen = os.path.join(os.path.dirname(sim_dir), "gen")
    cmd = ["avr-gcc", "-mmcu=atmega128", "-E", "-o", os.devnull, "-x", "c",
           "-I" + os.path.join(ROOT, "lib", "drl"), "-I" + os.path.join(ROOT, "lib", "drl", learner),
           "-I" + os.path.join(ROOT, "lib", "drl", "ve"), "-I" + os.path.join(ROOT, "apps", "LightGrid"),
           "-I" + gen, os.path.join(ROOT, "lib", "drl", "Drl.h")]
    import subprocess
    return subprocess.run(cmd, capture_output=True, text=True)


def test_the_centralized_learner_says_it_does_not_fit_a_mica2():
    done = _avr_preprocess("central", SETTING)
    assert done.returncode != 0
    assert "far more than a Mica2's 4 KB of RAM" in done.stderr
    # Two agents (a matrix game) fit: 243 bytes.
    assert _avr_preprocess("central", os.path.join(ROOT, "lib", "games", "climbing.game")).returncode == 0
    assert _avr_preprocess("il", SETTING).returncode == 0
