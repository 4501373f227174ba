"""TEP 106 semantics of the scheduler, run in the simulator."""

from TOSSIM import Tossim

SUCCESS, EBUSY = 0, 5


def booted(sim_app):
    t = Tossim([], app=sim_app("tests/TestScheduler"), motes=3)
    for m in range(3):
        t.getNode(m).bootAtTime(1000 + 7 * m)
    t.runFor(0.5)
    return t


def var(mote, name):
    return mote.getVariable("TestSchedulerC." + name).getData()


def test_tasks_run_first_in_first_out_and_tasks_posted_by_tasks_run(sim_app):
    t = booted(sim_app)
    for m in range(3):
        mote = t.getNode(m)
        # booted posts a, b, (a again: refused), c; a then posts a and d.
        assert var(mote, "log")[:var(mote, "logged")] == b"abcad"


def test_a_pending_task_cannot_be_posted_twice(sim_app):
    mote = booted(sim_app).getNode(0)
    assert var(mote, "firstPost") == SUCCESS
    assert var(mote, "repost") == EBUSY
    assert var(mote, "repostAfterRun") == SUCCESS   # once running, it is no longer pending


def test_each_task_is_one_event_and_the_queue_drains(sim_app):
    t = Tossim([], app=sim_app("tests/TestScheduler"), motes=1)
    t.getNode(0).bootAtTime(0)
    while t.runNextEvent():
        pass
    # boot, then one event for each of the five task runs, 100 ticks apart
    assert t.eventsRun() == 1 + 5
    assert t.time() == 5 * 100
    assert var(t.getNode(0), "logged") == 5
