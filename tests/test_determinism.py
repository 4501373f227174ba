"""Same inputs and seed, same result, bit for bit; another seed, another run."""

import os

from TOSSIM import Tossim
from conftest import run

VARYING = ("wall_seconds", "events_per_second", "sim_to_wall")


def batch(sim_dir, *args):
    done = run([os.path.join(sim_dir, "simapp")] + list(args))
    assert done.returncode == 0, done.stderr
    return {k: v for k, v in (line.split(": ", 1) for line in done.stdout.splitlines())
            if k not in VARYING}


def test_batch_runs_repeat_exactly(sim_app, tmp_path):
    sim_dir = sim_app("tests/RadioCounter")
    args = ["--motes", "12", "--seconds", "120", "--loss", "0.1", "--seed", "42"]
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first = batch(sim_dir, *args, "--serial-dir", str(tmp_path / "a"), "--trace", str(tmp_path / "a.trace"))
    second = batch(sim_dir, *args, "--serial-dir", str(tmp_path / "b"), "--trace", str(tmp_path / "b.trace"))
    assert first == second
    assert (tmp_path / "a.trace").read_bytes() == (tmp_path / "b.trace").read_bytes()
    for m in range(12):
        name = "mote-%d.bin" % m
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    assert int(first["congestion_backoffs"]) > 0 and int(first["rx_lost"]) > 0   # randomness was used


def test_another_seed_gives_another_trace(sim_app):
    sim_dir = sim_app("tests/RadioCounter")
    args = ["--motes", "12", "--seconds", "120", "--loss", "0.1"]
    one = batch(sim_dir, *args, "--seed", "1")
    two = batch(sim_dir, *args, "--seed", "2")
    assert one["trace_hash"] != two["trace_hash"]


def python_run(sim_dir, seed):
    t = Tossim([], app=sim_dir, motes=5)
    r = t.radio()
    for s in range(5):
        for d in range(5):
            if s != d:
                r.add(s, d, -60)
                r.setLoss(s, d, 0.2)
    t.randomSeed(seed)
    for m in range(5):
        t.getNode(m).bootAtTime(1_000_000 * (m + 1))
    t.runFor(60)
    return t.traceHash(), t.eventsRun(), [t.getNode(m).serialOutput() for m in range(5)], \
        [t.getNode(m).radioStats() for m in range(5)]


def test_python_api_runs_repeat_exactly(sim_app):
    sim_dir = sim_app("tests/RadioCounter")
    assert python_run(sim_dir, 9) == python_run(sim_dir, 9)
    assert python_run(sim_dir, 9)[0] != python_run(sim_dir, 10)[0]


def test_mote_random_streams_depend_on_the_seed(sim_app):
    # RandomC is seeded from the run's seed and the mote's id.
    sim_dir = sim_app("tests/TestScheduler")
    draws = []
    for seed in (1, 1, 2):
        t = Tossim([], app=sim_dir, motes=3)
        t.randomSeed(seed)
        for m in range(3):
            t.getNode(m).bootAtTime(1000)
        t.runFor(0.01)
        draws.append([tuple(t.getNode(m).getVariable("TestSchedulerC.draws").getData())
                      for m in range(3)])
    assert draws[0] == draws[1] != draws[2]
    assert len(set(draws[0])) == 3          # every mote its own sequence


def test_random_is_park_miller(sim_app):
    t = Tossim([], app=sim_app("tests/TestScheduler"), motes=1)
    t.getNode(0).bootAtTime(0)
    t.runFor(0.01)
    draws = t.getNode(0).getVariable("TestSchedulerC.draws").getData()
    state = t.getNode(0).getVariable("RandomMlcgC.seed").getData()
    m = 2 ** 31 - 1
    x = state * pow(pow(16807, 4, m), -1, m) % m     # the state before the four draws
    for d in draws:
        x = 16807 * x % m
        assert d == x & 0xFFFF
    assert x == state
