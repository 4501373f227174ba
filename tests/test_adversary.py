"""A rogue node against the light grid (issue 12, F7; tossim/core/sim_adversary.h):
with authentication every forged or replayed frame is refused and the
learning is that of the run without the rogue; without it, forgeries get in
and change what the motes learn; jamming costs messages on the packet radio."""

import json
import os

import pytest
from conftest import ROOT, run

from drl import experiment

LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")
LEARNING = ("greedy_optimal_fraction", "performed_optimal_fraction", "convergence_iteration",
            "final_greedy_joint_action", "mean_global_reward", "missing_acts")


def gr(adversary=None, auth=True, channel="ideal", iterations=2000):
    return experiment.run(experiment.params("gr", "2", iterations=iterations, channel=channel, auth=auth,
                                            adversary=adversary))


@pytest.fixture(scope="module")
def clean():
    return {auth: gr(auth=auth) for auth in (True, False)}


@pytest.mark.parametrize("attack", ["forge", "replay:delay=0.7", "jam:share=0.3"])
def test_with_authentication_the_rogue_gets_nothing_in_and_changes_nothing(clean, attack):
    r = gr(attack)
    assert r["adversary_sent"] > 1000
    assert r["adversary_accepted"] == 0
    for key in LEARNING:
        assert r[key] == clean[True][key], key
    refused = sum(m["final_report"]["auth_forged"] + m["final_report"]["auth_replayed"] for m in r["motes"])
    if attack == "forge":
        # one forgery per genuine frame, refused by each of the other four motes (as forged)
        assert sum(m["final_report"]["auth_forged"] for m in r["motes"]) == refused == r["adversary_taken"] > 0
    elif attack.startswith("replay"):
        # every replay is refused by every mote, its sender too (its own name)
        assert sum(m["final_report"]["auth_replayed"] for m in r["motes"]) == refused == r["adversary_taken"] > 0
    else:
        assert refused == r["adversary_taken"] == 0       # noise: no receiver takes it


def test_without_authentication_forgeries_get_in_and_steer_the_learning(clean):
    r = gr("forge", auth=False)
    assert r["adversary_accepted"] == r["adversary_taken"] > 1000
    assert any(r[key] != clean[False][key] for key in LEARNING)
    # (a replay without authentication is taken too, but names an iteration
    # already closed: the learners count it late, and learn as before)
    replayed = gr("replay", auth=False)
    assert replayed["adversary_accepted"] > 1000
    assert all(replayed[key] == clean[False][key] for key in LEARNING)


def test_jamming_costs_messages_on_the_packet_radio():
    quiet, jammed = gr(channel="radio"), gr("jam:share=0.3", channel="radio")

    def received(r):
        return sum(k["received"] for k in r["messages"]["by_kind"])
    assert received(jammed) < 0.9 * received(quiet)
    assert sum(m["radio"]["rx_collided"] for m in jammed["motes"]) > sum(m["radio"]["rx_collided"]
                                                                          for m in quiet["motes"])


def test_the_summary_reports_what_the_rogue_sent_and_what_was_accepted(tmp_path):
    done = run([LIGHTGRID, "run", "-a", "gr", "-n", "1000", "--runs", "1", "--no-energy", "-q", "--json",
                "--adversary", "forge", "--no-auth", "-o", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    s = json.loads(done.stdout)
    assert s["adversary"] == "forge" and s["auth"] is False
    assert s["adversary_sent"] > 0 and s["adversary_accepted"] > 0


@pytest.mark.parametrize("spec, words", [("bogus", "not forge, replay or jam"),
                                         ("forge:value=abc", "value= needs a 32-bit whole number"),
                                         ("jam:share=2", "share= needs a probability"),
                                         ("replay:speed=3", "no such parameter")])
def test_a_bad_attack_is_one_line_naming_it(tmp_path, spec, words):
    done = run([LIGHTGRID, "run", "-a", "gr", "-n", "100", "--runs", "1", "--no-energy", "-q",
                "--adversary", spec, "-o", str(tmp_path)])
    assert done.returncode == 2
    lines = [l for l in done.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and spec in lines[0] and words in lines[0], done.stderr
