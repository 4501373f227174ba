"""The light-grid testbed on the simulated Mica2 chip: a RoomNode image on
node 0 and five LightGrid images, on mica2-net's bit-level CC1000 channel,
for a few hundred iterations of Setting 2. Everything is read back from
the six serial dumps, as a researcher would from a real testbed."""

import os

import pytest

from drl import testbed
from test_learners import documented, kind_names

ITERATIONS = 120
MOTES = 5
# The period each learner's build uses over the radio (LightGridPeriod.h):
# its own need plus the room's 400 ms with authentication, in binary ms.
PERIOD_S = {"il": 650 / 1024, "dvf": 650 / 1024, "optdrl": 650 / 1024, "cql": 1250 / 1024}


@pytest.fixture(scope="module", params=["il", "dvf", "optdrl", "cql"])
def testbed_run(request):
    learner = request.param
    room_image, mote_image = testbed.build_mica2(learner, 2, ITERATIONS)
    assert testbed.period_ms(learner, 2) / 1024 == PERIOD_S[learner]
    seconds = 1.0 + PERIOD_S[learner] * (ITERATIONS + 4)
    run = testbed.run_chip(room_image, mote_image, MOTES, seconds)
    return learner, mote_image, run


def test_every_report_decodes_and_the_experiment_ends(testbed_run):
    learner, _, run = testbed_run
    assert run["chip"]["motes_crashed"] == 0
    room = run["room"]
    assert room["corrupt"] == 0 and room["errors"] == []
    assert [r["iteration"] for r in room["iterations"]] == list(range(ITERATIONS))
    assert room["status"]["flags"] & 4                      # ROOM_FINAL
    assert room["status"]["reports_dropped"] == 0
    for m, r in run["motes"].items():
        assert r["corrupt"] == 0 and r["errors"] == [], m
        final = r["final"]
        assert final["flags"] & 2, m                       # LIGHTGRID_FINAL
        # Iterations advance on every mote: all but the ones it lost.
        assert final["iteration"] + final["lost"] >= ITERATIONS - room["motes"][m]["missing"]
        assert final["iteration"] >= 0.9 * ITERATIONS, (learner, m, final)


def test_the_room_nodes_tallies_are_the_motes_own(testbed_run):
    learner, _, run = testbed_run
    room = run["room"]
    for m, r in run["motes"].items():
        tally = room["motes"][m]
        assert tally["acts"] + tally["missing"] == ITERATIONS
        # The room counted every act the mote learnt from, and some of those
        # whose answer the mote lost (the others never reached the room).
        final = r["final"]
        assert final["iteration"] <= tally["acts"] <= final["iteration"] + final["lost"], (learner, m, tally, final)
        outcome = r["room_traffic"]["outcome"]
        assert outcome["received"] - outcome["duplicate"] - outcome["late"] <= ITERATIONS
        acted = sum(1 for it in room["iterations"] if it["acted"] >> (m - 1) & 1)
        assert acted == tally["acts"]


def test_message_counts_are_what_the_learner_promises(testbed_run):
    learner, mote_image, run = testbed_run
    per_iteration = documented(learner, "2", os.path.dirname(mote_image))
    names = kind_names(learner)
    sent = {name: 0 for name in names.values()}
    failed = dict(sent)
    for r in run["motes"].values():
        for kind, t in r["traffic"].items():
            sent[names[kind]] += t["sent"]
            failed[names[kind]] += t["failed"]
    learnt = [r["final"]["iteration"] for r in run["motes"].values()]
    for name, n in per_iteration.items():
        # Every mote means to send its messages once per iteration it learns
        # in: what went out and what could not (on the chip's shared channel a
        # few broadcasts fail after their congestion backoffs) add up to that.
        assert sent[name] + failed[name] <= n * ITERATIONS, (learner, name, sent[name], failed[name])
        assert sent[name] + failed[name] >= n * min(learnt), (learner, name, sent[name], failed[name])
        assert failed[name] <= 0.05 * n * ITERATIONS, (learner, name, failed[name])
    for name in set(sent) - set(per_iteration):
        assert sent[name] == failed[name] == 0, (learner, name)
