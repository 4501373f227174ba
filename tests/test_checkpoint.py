"""The learner's checkpoints (tos/lib/checkpoint, issue 12): how a slot is
read back from an EEPROM image, and what the firmware makes of it."""

import json
import os
import struct

import pytest
from conftest import ROOT, one_error_line, run
from TOSSIM import Tossim

from tinyos import serial

from drl import checkpoint, experiment, simrun, testbed

C = checkpoint.constants()


def slot_bytes(sequence, body, image_tag=0x1234, regions=2, shape=0xBEEF, fmt=None, magic=None):
    header = checkpoint.HEADER.pack(C["CHECKPOINT_MAGIC"] if magic is None else magic,
                                    C["CHECKPOINT_FORMAT"] if fmt is None else fmt,
                                    regions, image_tag, sequence, len(body), shape, 0)
    crc = serial.crc16(body, serial.crc16(header[:checkpoint.CRC_COVERED]))
    return header[:checkpoint.CRC_COVERED] + struct.pack(">H", crc) + body


def eeprom(*slots):
    image = bytearray(b"\xff" * checkpoint.EEPROM_BYTES)
    for i, s in enumerate(slots):
        if s is not None:
            at = C["CHECKPOINT_EEPROM_BASE"] + i * C["CHECKPOINT_SLOT_BYTES"]
            image[at:at + len(s)] = s
    return image


def test_crc_is_tos_crc16():
    # CRC-16/XMODEM's check value, as tos/types/crc.h computes it
    assert serial.crc16(b"123456789") == 0x31C3


def test_the_header_is_the_firmware_s():
    assert checkpoint.HEADER.size == 18
    assert C["CHECKPOINT_EEPROM_BASE"] >= 64 and C["CHECKPOINT_SLOT_BYTES"] * 2 + C["CHECKPOINT_EEPROM_BASE"] <= 4096


def test_an_erased_eeprom_holds_nothing():
    image = eeprom()
    assert [s["problem"] for s in checkpoint.slots(image)] == ["empty", "empty"]
    assert checkpoint.latest(image) is None
    assert checkpoint.describe(image)[-1] == "resumes from: nothing (the learner starts afresh)"


def test_the_later_intact_slot_is_the_one_resumed():
    image = eeprom(slot_bytes(3, b"abc"), slot_bytes(4, b"abd"))
    assert checkpoint.latest(image)["slot"] == 1
    assert checkpoint.latest(image)["body"] == b"abd"


@pytest.mark.parametrize("where", ["body", "header"])
def test_a_corrupted_slot_falls_back_to_the_other(where):
    good, bad = slot_bytes(3, b"x" * 40), bytearray(slot_bytes(4, b"y" * 40))
    bad[30 if where == "body" else 9] ^= 0x01
    image = eeprom(good, bytes(bad))
    s = checkpoint.slots(image)
    assert s[1]["problem"] == "CRC mismatch (a torn or corrupted write)"
    assert checkpoint.latest(image)["sequence"] == 3


def test_a_torn_body_is_not_believed():
    # a save cut short: the new body half written over the old, the old header
    old = slot_bytes(2, b"o" * 40)
    torn = bytearray(old)
    torn[checkpoint.HEADER.size:checkpoint.HEADER.size + 20] = b"n" * 20
    assert not checkpoint.slots(eeprom(bytes(torn)))[0]["intact"]


def test_other_formats_and_sizes_are_refused():
    image = eeprom(slot_bytes(1, b"a", fmt=C["CHECKPOINT_FORMAT"] + 1),
                   slot_bytes(1, b"a", magic=0x1111))
    s = checkpoint.slots(image)
    assert s[0]["problem"].startswith("format")
    assert s[1]["problem"] == "no checkpoint header"


def test_an_image_file_of_the_wrong_size_is_refused(tmp_path):
    p = tmp_path / "eeprom.bin"
    p.write_bytes(b"\xff" * 100)
    with pytest.raises(checkpoint.CheckpointError, match="100 bytes"):
        checkpoint.read_image(str(p))


# ---- the firmware, in the simulator ------------------------------------------------

SETTING2 = os.path.join(ROOT, "lib", "lightgrid", "settings", "setting2.conf")
LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")
EVERY = 500        # LIGHTGRID_CHECKPOINT_EVERY's default
SETTING2_OPTIMA = {"02222", "11122"}


def grid(app, seed=5, iterations=60000, motes=5):
    t = Tossim([], app=app, motes=motes + 1)
    t.room().configure(SETTING2, "deterministic", 0.2, seed=seed, iterations=iterations)
    for k in range(1, motes + 1):
        t.getNode(k).bootAtTime(int(t.ticksPerSecond() * 0.01 * k))
    return t


def var(t, mote, name):
    return t.getNode(mote).getVariable("LightGridP." + name).getData()


def run_until(t, test, step=1.0, limit=2000):
    for _ in range(int(limit / step)):
        if test():
            return
        t.runFor(step)
    raise AssertionError("not reached in %s s" % limit)


def reboot(t, mote):
    t.getNode(mote).turnOff()
    t.runFor(0.3)
    t.getNode(mote).turnOn()


@pytest.fixture(scope="module")
def il_app():
    return experiment.build("il", "2")


@pytest.mark.slow
def test_a_rebooted_mote_resumes_and_the_team_still_converges():
    # Without evaluation phases: the one after iteration 3,000 would give the
    # mote time to finish that iteration's checkpoint before the reboot.
    r = experiment.run(experiment.params("il", "2", iterations=6000, reboot="2:3000", evaluate_every=0))
    motes = {m["mote"]: m["final_report"] for m in r["motes"]}
    # the last checkpoint before the reboot is the one of iteration 2,500
    assert motes[2]["resumed"] == 2500
    assert all(motes[k]["resumed"] == 0 for k in (1, 3, 4, 5))
    # saves every 500 iterations: the others 11 (none after the last), the
    # rebooted mote 5 since its boot (at 3,000 to 5,000 of its count)
    assert [motes[k]["checkpoints"] for k in (1, 3, 4, 5)] == [11] * 4
    assert motes[2]["checkpoints"] == 5
    # it lost the 500 iterations since that checkpoint and the ones it was off
    assert motes[2]["iteration"] == 6000 - 500 - r["missing_acts"]
    assert r["converged"] and r["final_greedy_joint_action"] in SETTING2_OPTIMA
    after = [w for w in r["windows"] if w["start"] >= 3000]
    assert all(w["greedy_optimal"] >= 0.99 for w in after)


def snapshot_after_reboot(app):
    res = simrun.batch(app, setting=SETTING2, seed=1, iterations=3200, channel="ideal",
                       reboot="2:3000", snapshot="2999,3002")
    return {v["iteration"]: v["greedy"] for v in res["room"]["snapshots"]}


def test_with_its_table_back_the_mote_plays_as_before_and_without_it_does_not(il_app):
    with_table = snapshot_after_reboot(il_app)
    assert with_table[2999] == with_table[3002] == "11122"
    afresh = snapshot_after_reboot(simrun.build(experiment.APP, dict(
        experiment.make_variables("il", SETTING2), CHECKPOINT="0")))
    assert afresh[2999] == "11122" and afresh[3002] != "11122"


def test_the_eeprom_holds_two_intact_checkpoints_in_turn(il_app):
    t = grid(il_app)
    run_until(t, lambda: var(t, 2, "checkpoints") == 3)
    slots = checkpoint.slots(t.getNode(2).eeprom())
    assert [s["intact"] for s in slots] == [True, True]
    # the third save went into slot 0 again, over the first
    assert [s["sequence"] for s in slots] == [3, 2]
    assert slots[0]["length"] == slots[1]["length"] > 9 * 3 + 18 * 1


def test_a_corrupted_checkpoint_is_rejected(il_app):
    t = grid(il_app)
    run_until(t, lambda: var(t, 2, "checkpoints") == 2)
    image = bytearray(t.getNode(2).eeprom())
    last = checkpoint.latest(bytes(image))
    assert last["sequence"] == 2
    at = last["address"] + checkpoint.HEADER.size + 3
    t.getNode(2).setEeprom(bytes([image[at] ^ 0x40]), at)
    assert checkpoint.latest(t.getNode(2).eeprom())["sequence"] == 1
    reboot(t, 2)
    assert var(t, 2, "resumed") == EVERY          # the older slot: iteration 500
    # both bad: the learner starts afresh
    first = checkpoint.slots(t.getNode(2).eeprom())[0]
    t.getNode(2).setEeprom(b"\x00", first["address"] + checkpoint.HEADER.size)
    reboot(t, 2)
    assert var(t, 2, "resumed") == 0 and var(t, 2, "completed") == 0


def test_a_save_torn_by_a_reset_falls_back_to_the_one_before(il_app):
    t = grid(il_app)
    # the third save (iteration 1,500) rewrites slot 0 over the first: cut it short
    run_until(t, lambda: var(t, 2, "checkpoints") == 2)
    run_until(t, lambda: var(t, 2, "saving") and var(t, 2, "completed") == 3 * EVERY, step=0.002)
    t.runFor(0.05)                                  # a few bytes in
    t.getNode(2).turnOff()
    torn = checkpoint.slots(t.getNode(2).eeprom())
    assert torn[0]["problem"] == "CRC mismatch (a torn or corrupted write)"
    assert torn[1]["intact"] and torn[1]["sequence"] == 2
    t.runFor(0.3)
    t.getNode(2).turnOn()
    assert var(t, 2, "resumed") == 2 * EVERY
    # and it saves on from there: its next checkpoint is number 3 again
    run_until(t, lambda: var(t, 2, "checkpoints") == 1)
    assert checkpoint.latest(t.getNode(2).eeprom())["sequence"] == 3


def test_a_checkpoint_of_another_image_is_not_restored(il_app):
    t = grid(il_app)
    run_until(t, lambda: var(t, 2, "checkpoints") == 1)
    image = t.getNode(2).eeprom()
    # GR keeps tables of the same shape, built from another reward
    g = grid(experiment.build("gr", "2"))
    g.getNode(2).setEeprom(image)
    g.runFor(1)
    assert var(g, 2, "resumed") == 0
    assert checkpoint.latest(g.getNode(2).eeprom())["image"] == checkpoint.latest(image)["image"]


def test_a_cell_is_programmed_at_most_once_every_two_checkpoints(il_app):
    res = simrun.batch(il_app, setting=SETTING2, seed=2, iterations=60000, per_mote=True)
    for mote, fields in simrun.per_mote(res).items():
        if mote == 0:
            continue
        # 120 saves into two slots, plus the boot epoch's own cells
        assert int(fields["eeprom_cell_max"]) == 60000 // EVERY // 2
        assert 0 < int(fields["eeprom_programmed"]) < 120 * 60


def test_a_checkpoint_too_big_to_save_is_reported():
    app = experiment.build("il", "2", defines="-DCHECKPOINT_BUFFER_BYTES=16")
    t = grid(app)
    run_until(t, lambda: var(t, 2, "completed") > EVERY + 2)
    assert var(t, 2, "checkpoints") == 0 and not var(t, 2, "saving")
    errors = testbed.mote_reports(t.getNode(2).serialOutput())["errors"]
    assert [(e["code"], e["heard"]) for e in errors] == [(5, 2)]     # LIGHTGRID_NO_CHECKPOINT, ESIZE
    assert testbed.ERROR_CODES[5] == "a checkpoint could not be saved"


# ---- on the chip network -----------------------------------------------------------

CHIP_EVERY = 50
CHIP_ITERATIONS = 120      # the room node test_lightgrid_chip builds too


def chip_mote(run, mote):
    return next(m for m in run["chip"]["per_mote"] if m["id"] == mote)


@pytest.fixture(scope="module")
def chip_reboot():
    """IL's testbed on mica2-net, checkpoints every 50 iterations, mote 2
    reset at about iteration 80."""
    room, mote = testbed.build_mica2("il", 2, CHIP_ITERATIONS, checkpoint=CHIP_EVERY)
    period = testbed.period_ms("il", 2, image=mote) / 1024
    seconds = 1.0 + period * (CHIP_ITERATIONS + 4)
    return testbed.run_chip(room, mote, 5, seconds, reboot=[(2, 1.0 + period * 80)], eeprom_out=[1, 2])


def test_on_the_chip_a_reset_mote_resumes_from_its_eeprom(chip_reboot):
    run = chip_reboot
    assert run["chip"]["motes_crashed"] == 0
    finals = {m: r["final"] for m, r in run["motes"].items()}
    assert finals[2]["resumed"] == CHIP_EVERY
    assert all(finals[m]["resumed"] == 0 for m in (1, 3, 4, 5))
    assert [finals[m]["checkpoints"] for m in (1, 3, 4, 5)] == [2] * 4     # at 50 and 100
    # it lost the 30 iterations since its checkpoint and one or two while
    # it restarted, and learnt on to the end from the table it had
    assert CHIP_ITERATIONS - 30 - 3 <= finals[2]["iteration"] <= CHIP_ITERATIONS - 30
    assert finals[2]["checkpoints"] == 0
    assert all(s["intact"] for s in checkpoint.slots(chip_mote(run, 1)["eeprom"]))
    assert checkpoint.latest(chip_mote(run, 2)["eeprom"])["sequence"] == 1


def test_on_the_chip_a_save_programs_only_what_changed(chip_reboot):
    m = chip_mote(chip_reboot, 1)
    per_byte_ms = m["eeprom_busy_cycles"] / m["eeprom_bytes_programmed"] / 7372.8
    assert per_byte_ms == pytest.approx(8.448, rel=0.01)
    # two saves, each onto an erased slot: at most every byte of each, and
    # the boot epoch's
    body = checkpoint.latest(m["eeprom"])["length"] + checkpoint.HEADER.size
    assert body < m["eeprom_bytes_programmed"] <= 2 * body + 4


@pytest.mark.parametrize("setting", ["1", "2", "3", "4"])
def test_the_largest_learner_s_checkpoint_fits_on_every_setting(setting):
    r = experiment.run(experiment.params("cql", setting, iterations=EVERY + 20))
    for m in r["motes"]:
        final = m["final_report"]
        assert final["checkpoints"] == 1, (setting, m["mote"])
        assert 200 < final["checkpoint_programmed"] <= C["CHECKPOINT_SLOT_BYTES"]
