"""Fixed point on the chip: a learner fed the same states and rewards
(apps/tests/TestLearnerReplay: a fixed generator instead of a room, the
random generator reseeded alike) ends with the same tables, bit for bit, on
the simulated ATmega128 (avr-gcc, 8-bit) and in the packet simulator (gcc,
x86-64). The chip's tables are read from its RAM at the end of the run."""

import ctypes
import os
import re
import struct

import pytest

from conftest import ROOT
from mica2_helpers import run_make
from drl import chip, learners, memory, testbed

APP = os.path.join(ROOT, "apps", "tests", "TestLearnerReplay")
ITERATIONS = 200
# Short waits: the mote is alone, so every neighbour's message times out.
DEFINES = "-DREPLAY_ITERATIONS=%d -DDRL_EXCHANGE_TIMEOUT_MS=20 -DDRL_CQL_HOP_MS=10" % ITERATIONS


def one_per_code_path():
    """The Mica2 learners, one per distinct set of declared tables: those
    that share their modules (GR and DR learn through IL's, FMQ-b through
    FMQ's) would replay the same code."""
    seen, chosen = set(), []
    for name in learners.on_mica2():
        l = learners.get(name)
        if (l.value_tables, l.other_tables) not in seen:
            seen.add((l.value_tables, l.other_tables))
            chosen.append(name)
    return chosen


LEARNERS = one_per_code_path()


def setting_of(learner):
    """Setting 2; for CQL a room with Setting 2's mote 1 alone, since CQL
    skips its update while any mote's TD part is missing, and here every
    other mote's would be."""
    if learner != "cql":
        return "2"
    text = open(os.path.join(ROOT, "lib", "lightgrid", "settings", "setting2.conf")).read()
    text = re.sub(r"(?m)^motes = .*$", "motes = 1", text)
    text = re.sub(r"(?m)^mote\.[2-9] = .*\n", "", text)
    text = re.sub(r"(?m)^stochastic_motes = .*$", "stochastic_motes = 1", text)
    path = os.path.join(APP, "build", "replay-one-mote.conf")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if not os.path.exists(path) or open(path).read() != text:
        with open(path, "w") as f:
            f.write(text)
    return path


def build(learner, target):
    words = ["DRL=%s" % learner, "SETTING=%s" % setting_of(learner), "DEFINES=%s" % DEFINES]
    done = run_make(["-s", target] + words, cwd=APP)
    assert done.returncode == 0, done.stderr
    where = run_make(["-s", "builddir"] + words, cwd=APP)
    return os.path.join(where.stdout.strip(), target)


def done_report(data):
    from drl import dump, messages
    cls = messages.load(os.path.join(APP, "TestLearnerReplay.h"), "replay_done", [APP])
    records, _ = dump.decode_stream(data)
    found = [messages.decode(cls, bytes.fromhex(r["payload"])) for r in records
             if r["am_type"] == cls.get_amType() and "payload" in r]
    assert len(found) == 1, records
    return found[0]


def tables_of(learner):
    """The learner's int16 tables, by symbol (the same in both builds)."""
    return memory.value_table_symbols(build(learner, "sim"), learner)


def on_chip(learner):
    image = os.path.join(build(learner, "mica2"), "main.exe")
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        r = chip.run(["1=%s" % image], 60.0, serial_dir=tmp, dump={1: tables_of(learner)})
        with open(os.path.join(tmp, "mote-1.bin"), "rb") as f:
            report = done_report(f.read())
    mote = r["per_mote"][0]
    return report, {name: mote["dump"][name] for name in tables_of(learner)}


def in_simulator(learner):
    import TOSSIM
    sim_dir = build(learner, "sim")
    t = TOSSIM.Tossim([], app=sim_dir, motes=2)
    t.getNode(1).bootAtTime(0)
    t.runFor(60.0)
    report = done_report(t.getNode(1).serialOutput())
    sizes = memory.data_symbols(os.path.join(sim_dir, "libtossim-app.so"))
    motes = memory.sim_max_motes(sim_dir)
    tables = {}
    for name in tables_of(learner):
        per_mote = sizes[name] // motes
        raw = (ctypes.c_uint8 * (per_mote * motes)).in_dll(t._lib, name)
        tables[name] = bytes(raw[per_mote:2 * per_mote])        # mote 1's copy
    return report, tables


@pytest.mark.parametrize("learner", LEARNERS)
def test_the_chip_and_the_simulator_learn_the_same_tables(learner):
    chip_report, chip_tables = on_chip(learner)
    sim_report, sim_tables = in_simulator(learner)
    assert chip_report["iterations"] == sim_report["iterations"] == ITERATIONS
    # The same actions were chosen, in the same order ...
    assert chip_report["actions_hash"] == sim_report["actions_hash"]
    assert chip_report["failed"] == sim_report["failed"]
    learnt = False
    for name in tables_of(learner):
        # ... and the tables (int16, little-endian on both) are the same bytes.
        assert chip_tables[name] == sim_tables[name], name
        learnt |= any(struct.unpack("<%dh" % (len(sim_tables[name]) // 2), sim_tables[name]))
    assert learnt, learner           # (CQL alone has no pair terms; its unary ones learn)
