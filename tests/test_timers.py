"""Virtual millisecond timers (TEP 102) on the simulated 1024 Hz counter."""

import collections
import os

import pytest
from TOSSIM import Tossim

TICKS_PER_MS = 10_000_000_000 // 1024     # simulator ticks per binary millisecond
TASK_LATENCY = 100
WRAP = 2 ** 32


def run_timers(sim_app, tmp_path, offsets, seconds=6.0, boot=12_345_678):
    t = Tossim([], app=sim_app("tests/TestTimers"), motes=len(offsets))
    log = tmp_path / "timers.log"
    f = open(log, "w")
    t.addChannel("TestTimers", f)
    for m, off in enumerate(offsets):
        t.getNode(m).setClockOffset(off)
        t.getNode(m).bootAtTime(boot)
    t.runFor(seconds)
    t.removeChannel("TestTimers", f)
    f.close()
    boots, fires = {}, collections.defaultdict(list)
    for line in open(log):
        head, rest = line.split(": ", 1)
        mote = int(head[head.index("(") + 1:head.index(")")])
        words = rest.split()
        if words[0] == "boot":
            boots[mote] = int(words[1])
        else:
            timer, local, sim, running, oneshot = map(int, words[1:])
            fires[mote, timer].append((local, sim, running, oneshot))
    return boots, fires


def test_periodic_timers_fire_every_period_exactly(sim_app, tmp_path):
    boots, fires = run_timers(sim_app, tmp_path, [0])
    t0 = boots[0]
    for timer, period in [(0, 100), (4, 7), (5, 13), (6, 64), (7, 1000), (8, 1024), (9, 4096)]:
        locals_ = [f[0] for f in fires[0, timer]]
        expected = [t0 + k * period for k in range(1, len(locals_) + 1)]
        assert locals_ == expected, timer
        # the run ends at tick 6144; a fire on that tick would run just after it
        assert len(locals_) == (6143 - t0) // period
        assert all(f[2] == 1 and f[3] == 0 for f in fires[0, timer])   # still running, periodic


def test_timers_fire_at_the_simulated_time_of_their_tick(sim_app, tmp_path):
    boots, fires = run_timers(sim_app, tmp_path, [0])
    for timer in (0, 4, 9):
        for local, sim, _, _ in fires[0, timer]:
            # the alarm fires on the tick boundary; the fired event is a task after it
            assert sim == local * TICKS_PER_MS + TASK_LATENCY


def test_one_shot_fires_once(sim_app, tmp_path):
    boots, fires = run_timers(sim_app, tmp_path, [0])
    assert [(f[0], f[2], f[3]) for f in fires[0, 1]] == [(boots[0] + 250, 0, 1)]


def test_stop_and_restart(sim_app, tmp_path):
    boots, fires = run_timers(sim_app, tmp_path, [0])
    t0 = boots[0]
    t2 = [f[0] for f in fires[0, 2]]
    # three periods of 333, stopped; a one-shot of 77 restarts it from there
    assert t2[:3] == [t0 + 333, t0 + 666, t0 + 999]
    assert [f[0] for f in fires[0, 3]] == [t0 + 999 + 77]
    restart = t0 + 999 + 77
    assert t2[3:] == [restart + 333 * k for k in range(1, len(t2) - 2)]
    assert len(t2) > 6


def test_timers_survive_the_32_bit_wrap(sim_app, tmp_path):
    # Mote 1's counter starts 600 ticks before 2^32: its timers cross the wrap.
    boots, fires = run_timers(sim_app, tmp_path, [0, WRAP - 600])
    assert boots[1] == (boots[0] + WRAP - 600) % WRAP
    for timer in range(10):
        plain = fires[0, timer]
        wrapped = fires[1, timer]
        assert len(plain) == len(wrapped) > 0, timer
        for (l0, s0, _, _), (l1, s1, _, _) in zip(plain, wrapped):
            assert (l1 - l0) % WRAP == WRAP - 600
            assert s0 == s1          # the same simulated instants
    assert any(f[0] < 1000 for f in fires[1, 0])   # it did wrap


def test_many_timers_share_one_alarm(sim_app, tmp_path):
    boots, fires = run_timers(sim_app, tmp_path, [0], seconds=2.0)
    timers_that_fired = {timer for (_, timer) in fires}
    assert timers_that_fired == set(range(9))   # 9 (4096 ms) has not come yet at 2 s
