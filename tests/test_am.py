"""TEP 116 active messages over the simulated radio (apps/tests/TestAM):
mote 0 sends, each round, a broadcast on type 10 (and at once a second one,
which must be refused), and a unicast on type 11 to mote 1 or 2 in turn.
Round 5's unicast is cancelled while it waits in the AM queue, round 6's
broadcast while it is in backoff on the radio."""

import pytest
from TOSSIM import Tossim

SUCCESS, FAIL, ESIZE, EOFF, EBUSY = 0, 1, 2, 4, 5
ROUNDS = 20
CANCEL_QUEUED, CANCEL_ON_RADIO = 5, 6


def run_am(sim_app, ideal=True):
    t = Tossim([], app=sim_app("tests/TestAM"), motes=3)
    r = t.radio()
    for s in range(3):
        for d in range(3):
            if s != d:
                r.add(s, d, -60.0)
    r.setIdeal(ideal)
    t.randomSeed(3)
    for m in range(3):
        t.getNode(m).bootAtTime(1000 + 123_457 * m)
    t.runFor(5)
    return t


def v(t, mote, name):
    return t.getNode(mote).getVariable("TestAMC." + name).getData()


@pytest.fixture(scope="module")
def ideal_run(sim_app):
    return run_am(sim_app)


def test_size_above_the_mtu_is_esize(ideal_run):
    assert v(ideal_run, 0, "oversize") == ESIZE


def test_send_while_pending_is_ebusy(ideal_run):
    assert v(ideal_run, 0, "busyRefusals") == ROUNDS


def test_send_done_follows_every_accepted_send(ideal_run):
    accepted = v(ideal_run, 0, "sendsAccepted")
    assert accepted == 2 * ROUNDS
    # one more: the send accepted while the radio was off, answered with EOFF
    assert v(ideal_run, 0, "offSend") == SUCCESS
    assert v(ideal_run, 0, "offSendDone") == EOFF
    assert v(ideal_run, 0, "sendDones") == accepted + 1
    assert v(ideal_run, 0, "sendDoneErrors") == 0


def test_cancel_is_answered_by_send_done_with_ecancel(ideal_run):
    assert v(ideal_run, 0, "cancelQueued") == SUCCESS
    assert v(ideal_run, 0, "cancelOnRadio") == SUCCESS
    assert v(ideal_run, 0, "cancelNothing") == FAIL
    assert v(ideal_run, 0, "cancelled") == 2


def test_broadcast_reaches_every_mote_and_unicast_only_its_destination(ideal_run):
    # round 6's broadcast was cancelled; round 5's unicast (odd: to mote 1) too
    for mote in (1, 2):
        assert v(ideal_run, mote, "receivedA") == ROUNDS - 1
        assert v(ideal_run, mote, "lastSource") == 0
    assert v(ideal_run, 1, "receivedB") == ROUNDS // 2 - 1
    assert v(ideal_run, 2, "receivedB") == ROUNDS // 2
    assert v(ideal_run, 0, "receivedA") == 0        # a mote does not hear itself


def test_snoop_gets_unicasts_for_other_motes(ideal_run):
    assert v(ideal_run, 1, "snoopedB") == ROUNDS // 2
    assert v(ideal_run, 2, "snoopedB") == ROUNDS // 2 - 1


def test_unicasts_are_acknowledged(ideal_run):
    assert v(ideal_run, 0, "acked") == ROUNDS - 1


def test_receive_buffer_swap(ideal_run):
    for mote in (1, 2):
        received = sum(v(ideal_run, mote, n) for n in ("receivedA", "receivedB", "snoopedB"))
        assert v(ideal_run, mote, "swapChecked") == received - 1
        assert v(ideal_run, mote, "swapBroken") == 0


def test_same_semantics_on_the_packet_radio(sim_app):
    t = run_am(sim_app, ideal=False)
    assert v(t, 0, "sendDones") == v(t, 0, "sendsAccepted") + 1
    for mote in (1, 2):
        got = v(t, mote, "receivedA") + v(t, mote, "receivedB") + v(t, mote, "snoopedB")
        stats = t.getNode(mote).radioStats()
        assert got == stats["rx_packets"]
        assert v(t, mote, "swapBroken") == 0
