"""mica2-net: several simulated Mica2 chips (simavr ATmega128s) with a CC1000
model on their pins and a bit-level channel between the radios.

The firmware is tests/c/avr/cc1000_test.c, bare C that drives the CC1000 only
through the pins (configuration bus on PD4/PD6/PD7, CHP_OUT on PA6, SPI as
slave, RSSI on ADC0) and reports over UART0 in text: a transmitter (tx), a
receiver (rx), and firmware that crashes (crash: a jump past the program;
stack: recursion into .bss), plus roles the fw fixture does not list (see
role()): receivers with a brief stack overflow inside an interrupt handler
(isrstack), a write just past .bss (overrun) and a .noinit array (noinit),
and a carrier on 914 MHz that never stops (jam).
Runs are a few simulated seconds at most.
"""

import json
import math
import os
import re
import subprocess
import time

import pytest

import mica2_helpers as m2
from drl import chip
from tinyos import serial

CPU_HZ = 7372800
BYTE_CYCLES = 3072
PRESET = {0x01: 0x51, 0x02: 0x00, 0x03: 0x00, 0x04: 0x50, 0x05: 0xF7, 0x06: 0x4F, 0x07: 0x03,
          0x08: 0x0E, 0x0A: 0x02, 0x0C: 0x58}
RX_LINE = re.compile(r"rx src=(\d+) dest=(\d+) len=(\d+) type=(\d+) seq=(\d+) off=(\d) crc=(ok|bad) "
                     r"rssi=(\d+) raw=([0-9a-f]{6})")


@pytest.fixture(scope="module")
def fw():
    chip.build()
    return chip.build_test_firmware()


def role(name):
    """The test firmware of a role chip.build_test_firmware() does not list
    (built with the others by the fw fixture)."""
    return os.path.join(chip.TEST_FIRMWARE_DIR, "build", "cc1000_%s.elf" % name)


def symbol(elf, name):
    """The value of a symbol of an AVR image, data addresses without 0x800000."""
    out = subprocess.run(["avr-nm", elf], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        fields = line.split()
        if len(fields) == 3 and fields[2] == name:
            return int(fields[0], 16) & 0xFFFF
    raise KeyError(name)


def parse(stdout):
    """{"run": {...}, "motes": {id: {...}}} from the `name: value` lines."""
    run, motes = {}, {}
    for line in stdout.splitlines():
        key, _, value = line.partition(": ")
        m = re.fullmatch(r"mote (\d+) (\w+)", key)
        if m:
            motes.setdefault(int(m.group(1)), {})[m.group(2)] = value
        else:
            run[key] = value
    return {"run": run, "motes": motes}


class Net:
    def __init__(self, done, serial_dir):
        self.done = done
        self.returncode = done.returncode
        self.stderr = done.stderr
        parsed = parse(done.stdout)
        self.run = parsed["run"]
        self.motes = parsed["motes"]
        self.serial_dir = serial_dir

    def mote(self, mote_id, name):
        value = self.motes[mote_id][name]
        return int(value) if re.fullmatch(r"\d+", value) else value

    def uart(self, mote_id):
        with open(os.path.join(self.serial_dir, "mote-%d.bin" % mote_id), "rb") as f:
            return f.read().decode("ascii", errors="replace")

    def lines(self, mote_id):
        """The whole lines (the last may still be going out of UART0)."""
        return self.uart(mote_id).split("\n")[:-1]

    def received(self, mote_id):
        got = [l for l in self.lines(mote_id) if l.startswith("rx ")]
        matches = [RX_LINE.fullmatch(l) for l in got]
        assert all(matches), got
        return matches


def net(args, tmp_path, expect=0):
    serial_dir = str(tmp_path / "serial")
    done = m2.run([chip.HARNESS] + [str(a) for a in args] + ["--serial-dir", serial_dir])
    assert done.returncode == expect, done.stderr
    return Net(done, serial_dir)


def motes(*specs):
    out = []
    for spec in specs:
        out += ["--mote", spec]
    return out


# --- the configuration bus ---------------------------------------------------------

def test_register_writes_decoded(fw, tmp_path):
    trace = tmp_path / "reg.txt"
    n = net(motes("1=%s" % fw["rx"]) + ["--seconds", "0.05", "--reg-trace", trace], tmp_path)
    writes = []
    for line in trace.read_text().splitlines():
        name, _, rest = line.partition(": ")
        mote, cycle, kind, addr, value = rest.split()
        assert name == "reg" and mote == "1"
        if kind == "write":
            writes.append((int(addr, 16), int(value, 16)))
    # the firmware's own order: reset, core on, PA_POW, modem, the preset
    assert writes[:2] == [(0x00, 0x3A), (0x00, 0x3B)]
    assert (0x11, 0x55) in writes and (0x10, 0x6F) in writes and (0x12, 0x70) in writes
    preset = [w for w in writes if w[0] in PRESET][:len(PRESET)]
    assert preset == sorted(PRESET.items())
    assert (0x0E, 0xA6) in writes and (0x0E, 0x26) in writes and (0x42, 0x3F) in writes
    regs = dict(kv.split("=") for kv in n.mote(1, "radio_registers").split())
    for addr, value in PRESET.items():
        assert int(regs["%02x" % addr], 16) == value
    assert regs["00"] == "11" and regs["11"] == "55"
    assert n.mote(1, "radio_register_writes") == len(writes)
    # RX channel and TX centre of TinyOS's default preset, 434.845 MHz
    assert abs(float(n.mote(1, "radio_rx_frequency_hz")) - 434.845e6) < 1e3
    assert n.uart(1).splitlines()[4] == "regs main=11 freq2a=51 pll=58 modem0=55"


def test_cal_complete_read_back(fw, tmp_path):
    n = net(motes("1=%s" % fw["rx"]) + ["--seconds", "0.05"], tmp_path)
    lines = n.uart(1).splitlines()
    assert lines[1] == "lock0=0"                 # in RX, not calibrated: no PLL lock
    for line in lines[2:4]:
        m = re.fullmatch(r"cal (rx|tx)=([0-9a-f]{2}) polls=(\d+) lock=(\d)", line)
        assert m, line
        assert int(m.group(2), 16) & 0x08          # CAL_COMPLETE
        assert int(m.group(2), 16) & 0x80 == 0     # CAL_START cleared by the firmware's 0x26
        assert int(m.group(3)) > 10                # it read 0 while calibrating
        assert m.group(4) == "1"                   # CHP_OUT: locked
    assert n.mote(1, "radio_calibrations") == 2


# --- frames ------------------------------------------------------------------------

def test_frame_received_with_correct_crc(fw, tmp_path):
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "1"], tmp_path)
    got = n.received(2)
    assert len(got) >= 10
    assert all(m and m.group(7) == "ok" for m in got)
    assert [int(m.group(1)) for m in got] == [1] * len(got)
    assert [int(m.group(5)) for m in got] == list(range(len(got)))
    assert int(got[0].group(2)) == 0xFFFF and int(got[0].group(3)) == 4 and int(got[0].group(4)) == 6
    sent = n.mote(1, "frames_sent")
    assert n.mote(2, "frames_heard") == sent and sent in (len(got), len(got) + 1)
    assert n.mote(1, "frames_sent_bad_crc") == 0
    # the transmitter's SPI: a second read of SPDR gives the byte received again
    assert all(l.endswith("spi_rereads_differ=0") for l in n.lines(1) if l.startswith("tx "))
    # RSSI at sync: -60 dBm plus the -100 dBm floor -> (49.2 - 60) / -51.3 V -> 71
    assert all(70 <= int(m.group(8)) <= 72 for m in got)


def test_receiver_bytes_are_inverted(fw, tmp_path):
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "0.5"], tmp_path)
    got = n.received(2)
    assert got
    for m in got:
        raw, off = int(m.group(9), 16), int(m.group(6))
        # what SPDR gave holds the complement of the sync word ...
        assert (raw >> (8 - off)) & 0xFFFF == 0xCC33
        # ... and the firmware found 0x33CC by inverting it
        assert (~raw >> (8 - off)) & 0xFFFF == 0x33CC


def test_spi_trace_holds_the_bytes_sent(fw, tmp_path):
    trace = tmp_path / "spi.txt"
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "1", "--spi-trace", trace],
            tmp_path)
    frames, bursts = [], {1: 0, 2: 0}
    for line in trace.read_text().splitlines():
        name, _, rest = line.partition(": ")
        mote, cycle, data = rest.split()
        assert name == "tx" and mote == "1" and int(cycle) > 0
        bursts[int(mote)] += 1
        data = bytes.fromhex(data)
        at = data.find(b"\xaa\x33\xcc")
        if at < 0 or len(data) < at + 3 + 7:
            continue
        body = data[at + 3:]
        length = body[4]
        if len(body) < 7 + length + 2:
            continue                    # cut short by the end of the run
        crc = body[7 + length] | body[8 + length] << 8
        assert serial.crc16(body[:7 + length]) == crc
        frames.append(body)
    assert len(frames) == n.mote(1, "frames_sent") >= 10
    assert frames[0][:7] == bytes.fromhex("ffff0001042206")
    assert [f[7] << 8 | f[8] for f in frames] == list(range(len(frames)))
    # every burst; the calibrations in TX, with PA_POW at 0, are none (the
    # receiver only calibrated in TX)
    assert bursts == {1: n.mote(1, "tx_bursts"), 2: 0} and n.mote(2, "tx_bursts") == 0


def test_sync_found_at_varying_bit_offsets(fw, tmp_path):
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "1.5"], tmp_path)
    offsets = [int(m.group(6)) for m in n.received(2)]
    assert len(set(offsets)) >= 4, offsets
    # and the first frame's offset changes with the seed (the sender's delay
    # is seeded from RSSI noise)
    firsts = set()
    for seed in range(1, 7):
        n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "0.3", "--seed", seed], tmp_path)
        firsts.add(int(n.received(2)[0].group(6)))
    assert len(firsts) >= 2, firsts


def test_two_transmitters_garble_the_frame_at_a_third(fw, tmp_path):
    n = net(motes("1-2=%s" % fw["tx"], "3=%s" % fw["rx"]) + ["--seconds", "1"], tmp_path)
    sent = n.mote(1, "frames_sent") + n.mote(2, "frames_sent")
    assert sent >= 20
    assert not [m for m in n.received(3) if m and m.group(7) == "ok"]
    assert n.mote(3, "frames_heard") == 0
    assert n.mote(3, "frames_missed_collision") == sent
    # each sender was transmitting its own frame meanwhile
    assert n.mote(1, "frames_missed_not_listening") == n.mote(2, "frames_sent")


def test_collisions_counted_with_more_than_64_bursts_on_the_air(fw, tmp_path):
    """64 jammers on 914 MHz transmit from boot on; motes 100 and 101 send on
    434 MHz, always at once. The channel looked at no more than 64 bursts
    per receiver tick, the jammers' being first in its list, so mote 102 saw
    neither sender and counted their frames as not listened to."""
    n = net(motes("1-64=%s" % role("jam"), "100-101=%s" % fw["tx"], "102=%s" % fw["rx"])
            + ["--seconds", "0.5"], tmp_path)
    sent = n.mote(100, "frames_sent") + n.mote(101, "frames_sent")
    assert sent >= 16
    assert n.mote(102, "frames_missed_collision") == sent
    assert n.mote(102, "frames_missed_not_listening") == 0


@pytest.mark.parametrize("gain,heard", [(-104, True), (-106, False), (-130, False)])
def test_reception_needs_the_receiver_sensitivity(fw, tmp_path, gain, heard):
    """A link below -105 dBm (the sensitivity) carries no bits: the
    receiver gets noise, and the channel counts the frames as too weak."""
    topo = tmp_path / "topo.txt"
    topo.write_text("gain 1 2 %d\n" % gain)
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "1", "--topology", topo], tmp_path)
    sent = n.mote(1, "frames_sent")
    assert sent >= 10
    if heard:
        assert n.mote(2, "frames_heard") == sent and n.mote(2, "frames_missed_weak") == 0
        assert len(n.received(2)) in (sent, sent - 1)
    else:
        assert n.received(2) == []
        assert n.mote(2, "frames_heard") == 0 and n.mote(2, "frames_missed_weak") == sent
        assert n.run["frames_missed_weak"] == str(sent)
        assert n.mote(2, "frames_missed_not_listening") == 0


def test_the_stronger_of_two_overlapping_frames_is_captured(fw, tmp_path):
    """Motes 1 and 2 send at once, always; at mote 3, mote 1 is 15 dB above
    mote 2 (more than the 10 dB capture margin): mote 1's frames get
    through, mote 2's are lost to the collision."""
    topo = tmp_path / "topo.txt"
    topo.write_text("gain 1 3 -60\ngain 2 3 -75\n")
    n = net(motes("1-2=%s" % fw["tx"], "3=%s" % fw["rx"]) + ["--seconds", "1", "--topology", topo], tmp_path)
    sent1, sent2 = n.mote(1, "frames_sent"), n.mote(2, "frames_sent")
    assert sent1 >= 10 and sent2 >= 10
    assert n.mote(3, "frames_heard") == sent1
    assert n.mote(3, "frames_missed_collision") == sent2
    got = n.received(3)
    assert len(got) in (sent1, sent1 - 1)
    assert all(m.group(1) == "1" and m.group(7) == "ok" for m in got)


def test_overlap_within_the_capture_margin_garbles_both(fw, tmp_path):
    topo = tmp_path / "topo.txt"
    topo.write_text("gain 1 3 -60\ngain 2 3 -68\n")
    n = net(motes("1-2=%s" % fw["tx"], "3=%s" % fw["rx"]) + ["--seconds", "1", "--topology", topo], tmp_path)
    sent = n.mote(1, "frames_sent") + n.mote(2, "frames_sent")
    assert sent >= 20
    assert n.mote(3, "frames_heard") == 0 and n.mote(3, "frames_missed_collision") == sent
    assert not [m for m in n.received(3) if m.group(7) == "ok"]


def test_loss_delivers_about_70_percent(fw, tmp_path):
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "3", "--loss", "0.3", "--seed", "11"],
            tmp_path)
    sent = n.mote(1, "frames_sent")
    heard = n.mote(2, "frames_heard")
    assert sent >= 45
    assert heard + n.mote(2, "frames_missed_loss") == sent
    sd = math.sqrt(sent * 0.7 * 0.3)
    assert abs(heard - 0.7 * sent) <= 3.3 * sd, (heard, sent)
    ok = [m for m in n.received(2) if m.group(7) == "ok"]
    assert len(ok) in (heard, heard - 1)        # the last one may still be on its way out of UART0
    assert not [m for m in n.received(2) if m.group(7) != "ok"]


def test_no_link_in_the_topology_nothing_heard(fw, tmp_path):
    topo = tmp_path / "topo.txt"
    # only 2 -> 1; a long comment's tail must not be read as a line of its own
    topo.write_text("# " + "x" * 700 + " gain 1 2 -50\n"
                    "gain 2 1 -50   # reverse only\n"
                    "noise 1 -98 4\n\n")
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "1", "--topology", topo], tmp_path)
    assert n.mote(1, "frames_sent") >= 10
    assert n.received(2) == []
    assert n.mote(2, "frames_heard") == 0
    assert n.mote(2, "frames_missed_not_listening") == 0    # no link: not counted at all
    assert n.run["topology"] == str(topo)


def test_rssi_counts_only_carriers_on_the_channel(fw, tmp_path):
    """Mote 3 transmits on 914 MHz all along: it raised the RSSI mote 2
    reads at 434 MHz as much as mote 1's carrier on its own channel did
    (-57 dBm instead of -60: 51 instead of 71), so CSMA at 434 MHz backed
    off for a sender at 914."""
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"], "3=%s" % role("jam")) + ["--seconds", "0.5"],
            tmp_path)
    assert n.mote(3, "radio_tx_cycles") > 0.4 * CPU_HZ
    got = n.received(2)
    assert len(got) >= 5 and all(m.group(7) == "ok" for m in got)
    assert all(70 <= int(m.group(8)) <= 72 for m in got), [m.group(8) for m in got]


def test_topology_gain_sets_the_rssi(fw, tmp_path):
    topo = tmp_path / "topo.txt"
    topo.write_text("gain 1 2 -80\n")
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "0.5", "--topology", topo], tmp_path)
    got = n.received(2)
    assert got
    # V = (-49.2 + 80) / 51.3 = 0.600 V; reading V / 3.0 * 1024 = 204
    assert all(202 <= int(m.group(8)) <= 206 for m in got)
    # nobody sending: -100 dBm floor (+- 1 dB) -> 0.990 V -> 338 +- 7
    noise = int(re.search(r"^rssi=(\d+)$", n.uart(2), re.M).group(1))
    assert 330 <= noise <= 346


# --- per-mote observations -------------------------------------------------------------

def test_node_ids_are_patched(fw, tmp_path):
    n = net(motes("300=%s" % fw["tx"], "5-6=%s" % fw["rx"]) + ["--seconds", "0.5"], tmp_path)
    assert n.uart(300).splitlines()[0] == "id=300 am=300"
    assert n.uart(5).splitlines()[0] == "id=5 am=5"
    assert n.uart(6).splitlines()[0] == "id=6 am=6"
    assert {int(m.group(1)) for m in n.received(6)} == {300}
    assert sorted(n.motes) == [5, 6, 300]


def test_boot_spread(fw, tmp_path):
    n = net(motes("1-4=%s" % fw["rx"]) + ["--seconds", "0.6", "--boot-spread", "0.5", "--seed", "2"],
            tmp_path)
    boots = [n.mote(m, "boot_cycle") for m in range(1, 5)]
    assert len(set(boots)) == 4 and all(0 <= b < 0.5 * CPU_HZ for b in boots)
    for m, b in zip(range(1, 5), boots):
        cycles = n.mote(m, "cycles")
        assert abs(cycles - (round(0.6 * CPU_HZ) - b)) <= 8
        assert sum(n.mote(m, "radio_%s_cycles" % r) for r in chip.RADIO_MODES) == cycles
    # without --boot-spread every mote boots at cycle 0
    assert net(motes("1-4=%s" % fw["rx"]) + ["--seconds", "0.6"], tmp_path).mote(3, "boot_cycle") == 0


def test_cpu_radio_stack_accounting(fw, tmp_path):
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "1"], tmp_path)
    for mote in (1, 2):
        cycles = n.mote(mote, "cycles")
        assert abs(cycles - CPU_HZ) <= 8
        cpu = [n.mote(mote, k) for k in n.motes[mote] if k.startswith("cpu_") and k.endswith("_cycles")]
        assert sum(cpu) == cycles
        assert n.mote(mote, "cpu_idle_cycles") > cycles // 2        # sleeps in IDLE between bytes
        radio = [n.mote(mote, "radio_%s_cycles" % m) for m in chip.RADIO_MODES]
        assert sum(radio) == cycles
        assert 10 < n.mote(mote, "stack_max_bytes") < 200
    assert n.mote(2, "radio_rx_cycles") > 0.95 * CPU_HZ
    tx = n.mote(1, "radio_tx_cycles")
    # 25 bytes a frame on the air, plus the turnarounds
    assert tx > n.mote(1, "frames_sent") * 25 * BYTE_CYCLES
    assert n.mote(1, "radio_tx_cycles_pa_pow_0x0f") > 0.8 * tx


def test_leds_and_power_save_with_blink(tmp_path):
    blink = m2.build_mica2("Blink").elf
    chip.build()
    n = net(motes("1=%s" % blink) + ["--seconds", "2.1"], tmp_path)
    # Led0 toggles every 250 binary ms: 8 changes in 2 s, lit half of the time
    assert n.mote(1, "led0_changes") >= 8
    assert abs(n.mote(1, "led0_lit_cycles") - CPU_HZ) < 0.1 * CPU_HZ
    # only Timer0 can wake it: TinyOS sleeps in power-save (simavr's UART
    # reset state, TXEN set, would have made it IDLE)
    assert n.mote(1, "cpu_power_save_cycles") > 0.95 * n.mote(1, "cycles")
    assert n.mote(1, "radio_power_down_cycles") == n.mote(1, "cycles")


def test_led_trace_has_blinks_timing(tmp_path):
    """Led0, Led1, Led2 toggle every 250, 500, 1000 binary ms (1.8, 3.6 and
    7.2 million cycles), in step, and never flash at boot."""
    blink = m2.build_mica2("Blink").elf
    trace = tmp_path / "leds.txt"
    net(motes("2=%s" % blink) + ["--seconds", "4.1", "--led-trace", trace], tmp_path)
    changes = {0: [], 1: [], 2: []}
    for line in trace.read_text().splitlines():
        kind, mote, cycle, led, state = line.split()
        assert kind == "led:" and mote == "2"
        changes[int(led)].append((int(cycle), state))
    for led, period in ((0, 1800000), (1, 3600000), (2, 7200000)):
        cycles = [c for c, _ in changes[led]]
        assert [s for _, s in changes[led]][:2] == ["on", "off"]
        assert len(cycles) >= 4 * 1800000 // period
        assert all(b - a == period for a, b in zip(cycles, cycles[1:]))


# --- failures ----------------------------------------------------------------------

def test_crash_is_reported_and_the_others_run_on(fw, tmp_path):
    n = net(motes("1=%s" % fw["crash"], "2=%s" % fw["tx"], "3=%s" % fw["rx"], "4=%s" % fw["stack"])
            + ["--seconds", "0.5"], tmp_path, expect=1)
    assert n.mote(1, "stop") == "crashed"
    assert n.mote(1, "stop_pc") == "0x1e000"
    assert n.mote(1, "stop_cycle") > 0
    assert "outside the program" in n.mote(1, "stop_reason")
    assert n.mote(4, "stop") == "crashed" and "stack overflow" in n.mote(4, "stop_reason")
    assert n.mote(2, "stop") == "running" and n.mote(3, "stop") == "running"
    assert n.mote(3, "frames_heard") == n.mote(2, "frames_sent") > 0
    assert n.run["motes_crashed"] == "2"
    errors = n.stderr.strip().splitlines()
    assert len(errors) == 2
    assert re.fullmatch(r"mica2-net: mote 1 crashed at cycle %d, pc 0x1e000: .*" % n.mote(1, "stop_cycle"),
                        errors[0])
    assert errors[1].startswith("mica2-net: mote 4 crashed at cycle %d, pc " % n.mote(4, "stop_cycle"))


def test_brief_stack_overflow_inside_an_interrupt_is_a_crash(fw, tmp_path):
    """The SPI interrupt's 50th byte calls a function whose frame takes SP 16
    bytes below .bss and returns: over long before the step's end, when
    SP was all the harness looked at, and the painted RAM just above .bss is
    left as it was."""
    n = net(motes("1=%s" % role("isrstack"), "2=%s" % fw["rx"]) + ["--seconds", "0.3"], tmp_path, expect=1)
    end = symbol(role("isrstack"), "_end")
    assert n.mote(1, "stop") == "crashed"
    assert n.mote(1, "stop_reason").startswith("stack overflow into .bss (SP 0x%04x;" % (end - 16))
    assert n.mote(1, "stack_lowest_sp") == end - 16 and n.mote(1, "bss_end") == end
    deep = symbol(role("isrstack"), "deep")
    assert deep <= int(n.mote(1, "stop_pc"), 16) < deep + 0x50     # inside the function
    # the 50th byte interrupt: after the boot's reports, well within 0.1 s
    assert 0.02 * CPU_HZ < n.mote(1, "stop_cycle") < 0.1 * CPU_HZ
    assert n.mote(2, "stop") == "running"


def test_write_just_above_bss_is_a_crash(fw, tmp_path):
    n = net(motes("1=%s" % role("overrun")) + ["--seconds", "0.1"], tmp_path, expect=1)
    assert n.mote(1, "stop") == "crashed"
    assert n.mote(1, "stop_reason").startswith(
        "the RAM just above .bss and .noinit (0x%04x) was overwritten" % symbol(role("overrun"), "_end"))
    assert "mote 1 crashed at cycle %d" % n.mote(1, "stop_cycle") in n.stderr


def test_noinit_is_static_data_not_stack(fw, tmp_path):
    """The RAM painted for the stack starts above .noinit (_end), not at
    __bss_end: the firmware's writes to its .noinit array are not stack."""
    image = role("noinit")
    assert symbol(image, "_end") == symbol(image, "__bss_end") + 64
    n = net(motes("1=%s" % image) + ["--seconds", "0.2"], tmp_path)
    assert n.mote(1, "stop") == "running"
    assert n.mote(1, "bss_end") == symbol(image, "_end")
    assert 10 < n.mote(1, "stack_max_bytes") < 100
    assert n.mote(1, "stack_lowest_sp") == 0x10FF - n.mote(1, "stack_max_bytes")


def test_unmodelled_data_rate_is_refused(fw, tmp_path):
    n = net(motes("1=%s" % fw["badmodem"], "2=%s" % fw["rx"]) + ["--seconds", "0.1"], tmp_path, expect=1)
    assert n.mote(1, "stop") == "failed"
    assert "MODEM0 0x45 is not modelled" in n.mote(1, "stop_reason")
    assert n.mote(2, "stop") == "running"


BAD_INPUTS = [
    (["--mote", "1={makefile}", "--seconds", "1"], "not an ELF"),
    (["--mote", "1={harness}", "--seconds", "1"], "not for the AVR"),
    (["--mote", "1=/no/such.elf", "--seconds", "1"], "/no/such.elf"),
    (["--mote", "65535={rx}", "--seconds", "1"], "65535"),
    (["--mote", "x1={rx}", "--seconds", "1"], "x1"),
    (["--mote", "3-1={rx}", "--seconds", "1"], "3-1"),
    (["--mote", "1-3={rx}", "--mote", "3-4={rx}", "--seconds", "1"], "overlap"),
    (["--mote", "1={rx}", "--seconds", "0"], "--seconds"),
    (["--mote", "1={rx}", "--seconds", "-2"], "--seconds"),
    (["--mote", "1={rx}"], "--seconds"),
    (["--seconds", "1"], "--mote"),
    (["--mote", "1={rx}", "--seconds", "1", "--loss", "-0.1"], "--loss"),
    (["--mote", "1={rx}", "--seconds", "1", "--loss", "1.5"], "--loss"),
    (["--mote", "1={rx}", "--seconds", "1", "--bogus"], "--bogus"),
    (["--mote", "1-2={rx}", "--seconds", "1", "--topology", "{topo_short}"], "topo_short.txt:2"),
    (["--mote", "1-2={rx}", "--seconds", "1", "--topology", "{topo_absent}"], "mote 7"),
    (["--mote", "1-2={rx}", "--seconds", "1", "--topology", "{topo_value}"], "'loud'"),
    (["--mote", "1-2={rx}", "--seconds", "1", "--topology", "{topo_loss}"], "loss 2"),
    (["--mote", "1-2={rx}", "--seconds", "1", "--topology", "{topo_word}"], "'gian'"),
    (["--mote", "1-2={rx}", "--seconds", "1", "--topology", "{topo_noise}"], "topo_noise.txt:2: mote 7"),
    (["--mote", "1-2={rx}", "--seconds", "1", "--topology", "{topo_noise_value}"], "'loud'"),
    (["--mote", "1-2={rx}", "--seconds", "1", "--topology", "{topo_lossy}", "--loss", "0.1"],
     "--loss and the loss lines of {topo_lossy} (line 2)"),
]


@pytest.mark.parametrize("args,named", BAD_INPUTS)
def test_bad_input_is_one_line_and_status_2(fw, tmp_path, args, named):
    files = {
        "topo_short": "gain 1 2 -50\ngain 1 2\n",
        "topo_absent": "gain 1 7 -50\n",
        "topo_value": "gain 1 2 loud\n",
        "topo_loss": "loss 1 2 2\n",
        "topo_word": "gian 1 2 -50\n",
        "topo_noise": "gain 1 2 -50\nnoise 7 -98 4\n",
        "topo_noise_value": "noise 1 loud 4\n",
        "topo_lossy": "gain 1 2 -50\nloss 1 2 0.2\n",
    }
    names = {"makefile": os.path.join(chip.TEST_FIRMWARE_DIR, "Makefile"), "harness": chip.HARNESS,
             "rx": fw["rx"]}
    for key, text in files.items():
        path = tmp_path / (key + ".txt")
        path.write_text(text)
        names[key] = str(path)
    done = m2.run([chip.HARNESS] + [a.format(**names) for a in args])
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert named.format(**names) in lines[0]
    assert done.stdout == ""


def test_loss_option_with_a_gain_only_topology(fw, tmp_path):
    """--loss is refused only with a topology that sets losses itself."""
    topo = tmp_path / "topo.txt"
    topo.write_text("gain 1 2 -60\nnoise 2 -98 4\n")
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "1", "--topology", topo, "--loss", "1"],
            tmp_path)
    assert n.mote(1, "frames_sent") >= 10 and n.mote(2, "frames_missed_loss") == n.mote(1, "frames_sent")


@pytest.fixture(scope="module")
def foreign_images(tmp_path_factory):
    """Tiny AVR images the ATmega128 cannot run: one for another family
    (atmega328p, avr5), one for the atmega2560 (avr6) and one for the
    atmega128 itself, both with 150 KB of constants in flash (the latter
    linked with a 256 KB text region)."""
    d = tmp_path_factory.mktemp("foreign")
    (d / "small.c").write_text("int main(void) { for (;;) ; }\n")
    (d / "big.c").write_text(
        "#include <avr/pgmspace.h>\n"
        + "".join("const unsigned char big%d[30000] PROGMEM = { %d };\n" % (i, i) for i in range(5))
        + "int main(void) { for (;;) ; }\n")
    builds = {
        "avr5": ["-mmcu=atmega328p", "small.c"],
        "avr6_big": ["-mmcu=atmega2560", "big.c"],
        "avr51_big": ["-mmcu=atmega128", "-Wl,--defsym=__TEXT_REGION_LENGTH__=256K", "big.c"],
    }
    out = {}
    for name, args in builds.items():
        out[name] = str(d / (name + ".elf"))
        done = subprocess.run(["avr-gcc", "-Os", "-o", out[name]] + args, cwd=d, capture_output=True,
                              text=True)
        assert done.returncode == 0, done.stderr
    return out


@pytest.mark.parametrize("kind,named", [
    ("avr5", "built for avr5, not for the ATmega128's avr51"),
    ("avr6_big", "built for avr6"),
    ("avr51_big", "needs 150"),
])
def test_images_the_atmega128_cannot_run_are_input_errors(fw, foreign_images, kind, named):
    """libsimavr aborted (status 134, no message) on an image bigger than the
    128 KB of flash, and ran another family's image as if it were one."""
    image = foreign_images[kind]
    done = m2.run([chip.HARNESS, "--mote", "1=%s" % fw["rx"], "--mote", "2=%s" % image, "--seconds", "0.1"])
    assert done.returncode == 2, (done.returncode, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and image in lines[0] and named in lines[0], done.stderr
    assert done.stdout == ""


def test_serial_dir_too_long_for_the_file_names(fw, tmp_path):
    """A --serial-dir whose D/mote-ID.bin would not fit in 4095 characters:
    the name was cut short, and the bytes went to D/mote-1.bi."""
    d = str(tmp_path)
    while len(d) < 4085 - 201:
        d = os.path.join(d, "d" * 200)
    d = os.path.join(d, "e" * (4085 - len(d) - 1))
    assert len(d) == 4085
    os.makedirs(d)
    done = m2.run([chip.HARNESS, "--mote", "1=%s" % fw["rx"], "--seconds", "0.1", "--serial-dir", d])
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "--serial-dir" in lines[0] and "too long" in lines[0]
    assert os.listdir(d) == [] and done.stdout == ""


def test_out_of_memory_for_the_image_name(fw, tmp_path):
    """strdup of the image's path failing (a preloaded strdup that always
    fails) is reported, not read as a path of NULL."""
    shim = tmp_path / "nostrdup.c"
    shim.write_text("#include <stddef.h>\nchar *strdup(const char *s) { (void)s; return NULL; }\n")
    subprocess.run(["gcc", "-shared", "-fPIC", "-o", str(tmp_path / "nostrdup.so"), str(shim)], check=True)
    env = dict(os.environ, LD_PRELOAD=str(tmp_path / "nostrdup.so"))
    done = subprocess.run([chip.HARNESS, "--mote", "1=%s" % fw["rx"], "--seconds", "0.1"], capture_output=True,
                          text=True, env=env)
    assert done.returncode == 1 and done.stderr == "mica2-net: out of memory\n", done.stderr
    assert done.stdout == ""


def test_help(fw):
    done = m2.run([chip.HARNESS, "--help"])
    assert done.returncode == 0
    for word in ("--mote", "--seconds", "--topology", "--loss", "--seed", "--serial-dir", "--spi-trace",
                 "--json"):
        assert word in done.stdout


# --- determinism, JSON -----------------------------------------------------------------

def test_same_seed_same_output(fw, tmp_path):
    outs = []
    for k in range(2):
        d = tmp_path / str(k)
        d.mkdir()
        args = motes("1=%s" % fw["tx"], "2-3=%s" % fw["rx"]) + ["--seconds", "0.6", "--loss", "0.2",
                                                                "--seed", "5", "--spi-trace", d / "spi"]
        n = net(args, d)
        files = {name: (d / "serial" / name).read_bytes() for name in sorted(os.listdir(d / "serial"))}
        outs.append((n.done.stdout, (d / "spi").read_text(), files))
    assert outs[0] == outs[1]
    other = net(motes("1=%s" % fw["tx"], "2-3=%s" % fw["rx"]) + ["--seconds", "0.6", "--loss", "0.2",
                                                                 "--seed", "6"], tmp_path)
    assert other.done.stdout != outs[0][0]


def test_json_report(fw, tmp_path):
    n = net(motes("1=%s" % fw["tx"], "2=%s" % fw["rx"]) + ["--seconds", "0.5", "--json"], tmp_path)
    report = json.loads(n.done.stdout)
    assert report["motes"] == 2 and [m["id"] for m in report["per_mote"]] == [1, 2]
    assert report["per_mote"][1]["frames_heard"] == report["per_mote"][0]["frames_sent"] > 0
    assert report["per_mote"][0]["stop"] == "running"


def test_faster_than_real_time(fw, tmp_path):
    """Two listening motes run many times faster than real time (20x and more on
    an idle machine; the bound here leaves room for a busy one)."""
    start = time.time()
    net(motes("1-2=%s" % fw["rx"]) + ["--seconds", "5"], tmp_path)
    assert time.time() - start < 1.0


# --- lightgrid chip ------------------------------------------------------------------

def lightgrid(*args):
    return subprocess.run([os.path.join(m2.ROOT, "scripts", "lightgrid")] + list(args),
                          capture_output=True, text=True)


def test_lightgrid_chip_summary_and_serial_counters(fw, tmp_path):
    counter = m2.build_mica2("tests/SerialCounter").elf
    done = lightgrid("chip", "--mote", "1=%s" % fw["tx"], "--mote", "2=%s" % fw["rx"],
                     "--mote", "3=%s" % counter, "--seconds", "1.05", "--serial-dir", str(tmp_path))
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "mote 1 (%s): running" % fw["tx"] in out
    m = re.search(r"mote 2 .*\n  packets: sent 0 frames .*heard (\d+) cleanly", out)
    assert m and int(m.group(1)) >= 10
    assert re.search(r"cpu: duty cycle [\d.]+ %; active", out)
    assert re.search(r"radio: .*rx [\d.]+ s, tx [\d.]+ s \(TX at PA_POW 0x00", out)
    assert "stack: " in out
    # SerialCounter counts on its serial port every 100 ms: decoded by AM type
    m = re.search(r"serial: serial_counter_msg \(last of (\d+)\): counter (\d+)", out)
    assert m and int(m.group(1)) >= 9 and int(m.group(2)) == int(m.group(1)) - 1
    assert os.path.exists(tmp_path / "mote-3.bin")


def test_lightgrid_chip_json_and_errors(fw, tmp_path):
    done = lightgrid("chip", "--mote", "1=%s" % fw["rx"], "--seconds", "0.2", "--json")
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["per_mote"][0]["id"] == 1 and report["per_mote"][0]["serial"] == {}
    bad = lightgrid("chip", "--mote", "1=/no/such.elf", "--seconds", "1")
    assert bad.returncode != 0
    assert len(bad.stderr.strip().splitlines()) == 1 and "Traceback" not in bad.stderr
    assert "/no/such.elf" in bad.stderr
    crash = lightgrid("chip", "--mote", "1=%s" % fw["crash"], "--mote", "2=%s" % fw["rx"], "--seconds", "0.2")
    assert crash.returncode == 1
    assert "mote 1 (%s): crashed at cycle" % fw["crash"] in crash.stdout
    assert "mote 2 (%s): running" % fw["rx"] in crash.stdout
    assert "mote 1 crashed at cycle" in crash.stderr
