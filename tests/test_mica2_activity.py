"""ActivityTime on the Mica2 (platforms/mica2/ActivityTimeC: the CPU's awake
time on Timer3, the CC1000's receive and transmit time from its state
changes) against the chip network's own counters.

apps/tests/TestActivityTime runs on two simulated Mica2 chips (mica2-net): 4 s
with the radio off (power-save between busy spells of 12 ms every 125 ms),
4 s listening, 4 s sending a frame every 62.5 ms, 4 s off again, then a last
report; it reads the three values every second and sends them over serial
64 ms later. The harness counts CPU cycles by sleep mode and radio cycles by
CC1000 mode, but only at the end of a run; the run is deterministic, so
running it again to just after a reading (CHECKPOINTS) gives the harness's
counts there. The readings come 32 ms after a busy spell began (and a frame
was sent), so the 25 ms that a checkpoint run goes on past its reading are
quiet the same way every time, and differences between two readings of a
phase compare like with like.

The tolerances, from what the meter cannot see or rounds:
 - every value is read as whole milliseconds, rounded down: 1 ms each;
 - the CPU: handlers the meter does not hook (Timer0's compare, the UART's)
   that wake the MCU are not counted; this application wakes it that way
   about 50 times a second (timers, serial bytes) for under 400 cycles
   each: at most 3 ms a second under the harness. The radio's interrupt
   handlers count the chip's 4 cycles of wake-up and 4 of interrupt
   response, which simavr 1.6 does not spend: at most 8 cycles a radio byte
   (3072 cycles) over the harness;
 - the radio: every change of state is stamped in 1/1024 s, so each stretch
   of RX or TX is off by less than a tick either way, and those errors
   mostly cancel; receive plus transmit changes only where the radio starts
   and stops, so their sum is off by at most a tick each time.
Measured (both motes): the CPU 2.3 % (6.9 ms in 3 s) under the harness with
the radio off, within 0.1 % listening and sending, 0.8 % under over the
run; RX and TX each within 5 ms, their sum within 1 ms.
"""

import math
import os

import pytest

import mica2_helpers as m2
from drl import chip, dump, messages

APP = "tests/TestActivityTime"
HEADER = os.path.join(m2.APPS, "tests", "TestActivityTime", "TestActivityTime.h")
MOTES = (1, 2)
PHASES = 4
SECONDS = 16.4                  # the last values are read at about 16.26 s
CHECKPOINTS = (0, 3, 4, 7, 8, 11, 12, 15, 16)   # each phase's first and last reading, the last
PAST_READING_S = 0.025          # how far a checkpoint run goes past its reading
CYCLES_PER_MS = m2.CPU_HZ / 1000.0
BYTE_CYCLES = 3072              # one radio byte at 19.2 kbit/s Manchester
UNHOOKED_MS_PER_S = 3.0         # handlers the meter does not see, per second
CHIP_ONLY_CYCLES = 8            # per radio byte: the chip's wake-up and response


def harness_ms(mote, what):
    return mote["%s_cycles" % what] / CYCLES_PER_MS


def net(image, seconds, tmp_path, name):
    """Runs both motes for `seconds`; returns (harness counts by mote id,
    the reports by mote id)."""
    serial_dir = str(tmp_path / name)
    os.makedirs(serial_dir)
    report = chip.run(["%d-%d=%s" % (MOTES[0], MOTES[-1], image)], seconds, serial_dir=serial_dir)
    assert report["exit_status"] == 0, report["errors"]
    cls = messages.load(HEADER, "activity_time_report")
    counts, reports = {}, {}
    for m in report["per_mote"]:
        with open(os.path.join(serial_dir, "mote-%d.bin" % m["id"]), "rb") as f:
            records, stats = dump.decode_stream(f.read(), cls)
        assert dump.corrupt_count(stats) == 0
        counts[m["id"]] = m
        reports[m["id"]] = [r for r in records if r["am_type"] == cls.get_amType()]
    return counts, reports


@pytest.fixture(scope="module")
def image():
    return m2.build_mica2(APP).elf


@pytest.fixture(scope="module")
def runs(image, tmp_path_factory):
    """The whole run, and one run to just past each reading of CHECKPOINTS:
    {"end": counts, "reports": reports, "at": {seq: counts}}."""
    tmp = tmp_path_factory.mktemp("activity")
    end, reports = net(image, SECONDS, tmp, "whole")
    at = {}
    for seq in CHECKPOINTS:
        # LocalTime counts from Timer0's start, a few ms after reset.
        seconds = reports[MOTES[0]][seq]["local_ms"] / 1024.0 + PAST_READING_S
        counts, early = net(image, seconds, tmp, "reading-%d" % seq)
        for mote in MOTES:
            # The same run, cut short: the same reports up to there (the
            # one just read not sent yet).
            assert early[mote] == reports[mote][:seq]
        at[seq] = counts
    return {"end": end, "reports": reports, "at": at}


def test_reports_in_order_and_never_decreasing(runs):
    for mote in MOTES:
        reports = runs["reports"][mote]
        assert [r["seq"] for r in reports] == list(range(4 * PHASES + 1))
        assert [r["phase"] for r in reports] == [k * PHASES // 16 for k in range(16)] + [PHASES]
        assert [r["final"] for r in reports] == [0] * 16 + [1]
        assert all(r["node"] == mote for r in reports)
        for before, after in zip(reports, reports[1:]):
            for field in ("cpu_ms", "radio_tx_ms", "radio_rx_ms"):
                assert after[field] >= before[field], (mote, after["seq"], field)
            # busy spells all through the four phases
            assert after["cpu_ms"] > before["cpu_ms"]
            if (before["phase"], after["phase"]) in ((0, 0), (3, 3), (3, PHASES)):
                assert after["radio_rx_ms"] == before["radio_rx_ms"]
                assert after["radio_tx_ms"] == before["radio_tx_ms"]
            if before["phase"] == after["phase"] == 1:
                assert after["radio_tx_ms"] == before["radio_tx_ms"]
                # listening all the time, in 1/1024 s ticks rounded down to ms
                assert abs(after["radio_rx_ms"] - before["radio_rx_ms"] - 1000) <= 1
        assert reports[-1]["sent"] >= 50


def cpu_bounds(harness_cpu_ms, seconds, radio_cycles):
    """What the mote may report for a stretch the harness counted as
    harness_cpu_ms of active time, `seconds` long, with the radio on for
    radio_cycles: (lowest, highest)."""
    chip_only_ms = CHIP_ONLY_CYCLES * radio_cycles / BYTE_CYCLES / CYCLES_PER_MS
    return (harness_cpu_ms - 2 - UNHOOKED_MS_PER_S * seconds, harness_cpu_ms + 2 + chip_only_ms)


def test_boot(runs):
    """The first report, 0.53 s in: the boot (counted on the clk/1024 boot
    clock until Boot.booted) and the radio's calibration at boot (3 ms in RX,
    3 ms in TX, stamped on the boot clock too)."""
    for mote in MOTES:
        r = runs["reports"][mote][0]
        h = runs["at"][0][mote]
        assert r["radio_rx_ms"] >= 1 and r["radio_tx_ms"] >= 1
        assert abs(r["radio_rx_ms"] - harness_ms(h, "radio_rx")) <= 2
        assert abs(r["radio_tx_ms"] - harness_ms(h, "radio_tx")) <= 2
        low, high = cpu_bounds(harness_ms(h, "cpu_active"), r["local_ms"] / 1024.0, 0)
        assert low <= r["cpu_ms"] <= high, (mote, r["cpu_ms"], harness_ms(h, "cpu_active"))


@pytest.mark.parametrize("phase", range(PHASES))
def test_each_phase(runs, phase):
    """From the first report of a phase to its last: the CPU's active time
    and the radio's receive plus transmit time against the harness's."""
    first, last = 4 * phase, 4 * phase + 3
    for mote in MOTES:
        a, b = runs["reports"][mote][first], runs["reports"][mote][last]
        ha, hb = runs["at"][first][mote], runs["at"][last][mote]
        seconds = (b["local_ms"] - a["local_ms"]) / 1024.0
        radio_cycles = (hb["radio_rx_cycles"] + hb["radio_tx_cycles"]
                        - ha["radio_rx_cycles"] - ha["radio_tx_cycles"])
        cpu = b["cpu_ms"] - a["cpu_ms"]
        harness_cpu = harness_ms(hb, "cpu_active") - harness_ms(ha, "cpu_active")
        low, high = cpu_bounds(harness_cpu, seconds, radio_cycles)
        assert low <= cpu <= high, (mote, phase, cpu, harness_cpu)
        radio = b["radio_rx_ms"] + b["radio_tx_ms"] - a["radio_rx_ms"] - a["radio_tx_ms"]
        assert abs(radio - radio_cycles / CYCLES_PER_MS) <= 2, (mote, phase, radio)
        if phase in (0, 3):
            assert radio == radio_cycles == 0
            assert hb["cpu_power_save_cycles"] > ha["cpu_power_save_cycles"]
        else:
            assert radio_cycles > 0.99 * seconds * m2.CPU_HZ
        if phase == 1:
            assert b["radio_tx_ms"] == a["radio_tx_ms"] and hb["radio_tx_cycles"] == ha["radio_tx_cycles"]


def test_whole_run(runs):
    """The last reading, with the radio off, against the harness's counts
    just after it; and the harness at the end of the run, which adds only
    the last report's sending and the MCU asleep."""
    for mote in MOTES:
        r = runs["reports"][mote][-1]
        h = runs["at"][16][mote]
        end = runs["end"][mote]
        assert end["radio_rx_cycles"] == h["radio_rx_cycles"]
        assert end["radio_tx_cycles"] == h["radio_tx_cycles"]
        assert 0 < end["cpu_active_cycles"] - h["cpu_active_cycles"] < 10 * CYCLES_PER_MS
        radio_cycles = h["radio_rx_cycles"] + h["radio_tx_cycles"]
        low, high = cpu_bounds(harness_ms(h, "cpu_active"), r["local_ms"] / 1024.0, radio_cycles)
        assert low <= r["cpu_ms"] <= high, (mote, r["cpu_ms"], harness_ms(h, "cpu_active"))
        # and the bounds are narrow: 3 % of the active time apart
        assert high - low < 0.04 * harness_ms(h, "cpu_active")
        # RX plus TX: off by a tick at most where the radio came on and
        # went off (the calibration at boot, phase 1's start, phase 3's).
        radio = r["radio_rx_ms"] + r["radio_tx_ms"]
        assert abs(radio - radio_cycles / CYCLES_PER_MS) <= 4, (mote, radio)
        # Each alone: under a tick at each change between them (a frame's
        # start and end), errors that mostly cancel; 2 + sqrt(n) ticks is
        # some 4 standard deviations (sqrt(n / 12)) of n independent ones.
        changes = 2 * h["frames_sent"] + 4
        for what in ("radio_rx", "radio_tx"):
            value = r[what + "_ms"]
            assert abs(value - harness_ms(h, what)) <= 2 + math.sqrt(changes), (mote, what, value)
        assert h["frames_sent"] == r["sent"]


def test_meter_cost(image):
    """What ActivityTimeC adds to an image: ROM and RAM, against the same
    application with an ActivityTime that measures nothing."""
    with_meter = m2.rom_ram(m2.build_mica2(APP).stdout)
    without = m2.rom_ram(m2.build_mica2(APP, builddir="build/no-meter", cflags="-DACTIVITY_NO_METER").stdout)
    rom, ram = with_meter[0] - without[0], with_meter[1] - without[1]
    assert 0 < rom <= 1600, rom
    assert 0 < ram <= 36, ram
