"""The CC1000 stack on simulated Mica2 chips: RadioCounter images, unmodified
but for their build options, on the chip network (mica2-net), each mote's
serial reports decoded and compared with what the CC1000 models saw.

Every run here is a few tens of simulated seconds: a RadioCounter mote sends
4 frames a second, so a minute gives about 240 frames a mote, enough for the
bounds below.
"""

import os

import pytest

import mica2_helpers as m2
from drl import chip, dump, messages, simrun
from tinyos import serial

APP = "tests/RadioCounter"
HEADER = os.path.join(m2.APPS, "tests", "RadioCounter", "RadioCounter.h")
PERIOD_S = 0.25
LIMIT = 200                     # frames a mote sends in the tests that count them all
SECONDS = 62                    # LIMIT frames, then a report (every 10.24 s) with final tallies
FRAME_PAYLOAD = 2               # radio_count_msg: one nx_uint16_t


def build(name, cflags=""):
    return m2.build_mica2(APP, builddir="build/" + name if name else None, cflags=cflags).elf


@pytest.fixture(scope="module")
def images():
    return {
        "plain": build(None),
        "limit": build("limit", "-DRADIO_COUNT_LIMIT=%d" % LIMIT),
        "unicast": build("unicast-2", "-DRADIO_COUNT_DEST=2"),
        "listen": build("listen", "-DRADIO_COUNT_PERIOD_MS=0"),
        "no_cca": build("no-cca", "-DCC1K_NO_CCA"),
    }


def net(specs, seconds, tmp_path, reports=True, **options):
    """Runs the chip network; returns (report, {mote id: last radio_count_report}),
    the reports checked to be there unless reports is False."""
    serial_dir = str(tmp_path / "serial")
    os.makedirs(serial_dir, exist_ok=True)
    report = chip.run(specs, seconds, serial_dir=serial_dir, **options)
    assert report["exit_status"] == 0, report["errors"]
    cls = messages.load(HEADER, "radio_count_report")
    counters = {}
    for m in report["per_mote"]:
        with open(os.path.join(serial_dir, "mote-%d.bin" % m["id"]), "rb") as f:
            records, stats = dump.decode_stream(f.read(), cls)
        assert stats.bad_crc == 0 and (records or not reports), "mote %d: no clean report" % m["id"]
        if records:
            counters[m["id"]] = records[-1]
    return report, counters


def per_mote(report):
    return {m["id"]: m for m in report["per_mote"]}


# --- delivery and the motes' own counters ----------------------------------------------

# Two motes lose nothing; six lose some frames to collisions: a mote whose
# backoff ends within the CC1000's turnaround (an RSSI sample, then 270 us
# with the PA off while the synthesizer settles) of another's finds the
# channel clear too. 936 of 1,000 heard with seed 1.
@pytest.mark.parametrize("motes, share", [(2, 0.95), (6, 0.90)])
def test_radio_counters_in_range_deliver_most(images, tmp_path, motes, share):
    report, counters = net(["1-%d=%s" % (motes, images["limit"])], SECONDS, tmp_path,
                           boot_spread=1.0)
    model = per_mote(report)
    for mote, c in counters.items():
        assert c["node"] == mote
        assert c["sent"] == LIMIT and c["send_failed"] == 0
        others = sum(counters[o]["sent"] for o in counters if o != mote)
        assert c["received"] >= share * others, (mote, c["received"], others)
        # What the mote counted is what its chip's radio saw.
        assert model[mote]["frames_sent"] == c["sent"]
        assert model[mote]["frames_heard"] == c["received"]


def test_frame_on_the_spi_stream_decodes(images, tmp_path):
    """The bytes mote 1's firmware put on air, read with the CC1000 framing:
    preamble, sync 0x33 0xCC, header, payload, CRC-16 low byte first."""
    trace = tmp_path / "spi.txt"
    net(["1=%s" % images["plain"], "2=%s" % images["listen"]], 3, tmp_path, reports=False,
        spi_trace=str(trace))
    bursts = [bytes.fromhex(line.split()[3]) for line in trace.read_text().splitlines()
              if line.split()[1] == "1"]
    assert len(bursts) >= 10
    # The last burst may be cut by the end of the run.
    for counter, burst in enumerate(bursts[:-1], start=1):
        f = decode_frame(burst)
        assert f is not None, burst.hex()
        assert f["preamble"] == 6
        assert f["dest"] == 0xFFFF and f["source"] == 1 and f["group"] == 0x22 and f["type"] == 6
        assert f["length"] == FRAME_PAYLOAD
        assert f["payload"] == counter.to_bytes(FRAME_PAYLOAD, "big")
        assert f["crc_ok"]
        # Three flush bytes follow the CRC; the mode switch cuts the last.
        assert f["rest"][:2] == b"\xaa\xaa" and len(f["rest"]) <= 3


def decode_frame(burst):
    """Fields of the frame in one transmit burst, or None if it holds none."""
    i = 0
    while i < len(burst) and burst[i] == 0xAA:
        i += 1
    if i < 3 or burst[i:i + 2] != b"\x33\xcc":
        return None
    header = burst[i + 2:i + 9]
    length = header[4]
    payload = burst[i + 9:i + 9 + length]
    crc = burst[i + 9 + length:i + 11 + length]
    return {"preamble": i, "dest": int.from_bytes(header[0:2], "big"),
            "source": int.from_bytes(header[2:4], "big"), "length": length, "group": header[5],
            "type": header[6], "payload": payload, "rest": burst[i + 11 + length:],
            "crc_ok": len(crc) == 2 and crc[0] | crc[1] << 8 == serial.crc16(header + payload)}


def test_bad_crc_and_over_long_frames_are_dropped(images, tmp_path):
    """A bare-C sender cycles through a good RadioCounter frame, the same with
    its CRC broken, and one whose length byte says 200: the RadioCounter
    mote counts exactly the good ones, and writing past its receive buffer
    would have shown as a crash or a stopped count."""
    mixed = chip.build_test_firmware()["mixed"]
    trace = tmp_path / "spi.txt"
    report, counters = net(["1=%s" % mixed, "2=%s" % images["listen"]], 12, tmp_path, reports=False,
                           spi_trace=str(trace))
    assert per_mote(report)[2]["stop"] == "running"
    starts = [int(line.split()[2]) for line in trace.read_text().splitlines()]
    # The bad-CRC frames did reach mote 2's radio whole (the channel counts a
    # frame heard when its length's worth of bytes came through; an
    # over-long one never does): the engine, not the air, dropped them.
    complete = sum(1 for i in range(len(starts)) if i % 3 != 2)
    assert per_mote(report)[2]["frames_heard"] >= complete - 1
    assert len(starts) >= 30
    # RadioCounter reports every 10,240 binary ms, i.e. at 10 s: the good
    # frames (every third, from the first) sent by then.
    report_cycle = 10 * m2.CPU_HZ
    good = sum(1 for i, c in enumerate(starts) if i % 3 == 0 and c < report_cycle)
    assert good - 1 <= counters[2]["received"] <= good, (counters[2]["received"], good)
    assert counters[2]["last_source"] == 1


# --- link-layer acks --------------------------------------------------------------------

def test_unicast_acked_when_the_receiver_hears(images, tmp_path):
    report, counters = net(["1=%s" % images["unicast"], "2=%s" % images["listen"]], 12, tmp_path)
    c = counters[1]
    assert c["sent"] >= 35
    assert c["acked"] == c["sent"] == counters[2]["received"]
    assert per_mote(report)[2]["acks_sent"] >= c["acked"]


def test_unicast_heard_but_ack_lost_is_not_acked(images, tmp_path):
    """Only the link 1 -> 2 exists: mote 2 gets every frame and acks it, and
    mote 1 hears none of the acks."""
    topo = tmp_path / "topo.txt"
    topo.write_text("gain 1 2 -60\n")
    report, counters = net(["1=%s" % images["unicast"], "2=%s" % images["listen"]], 12, tmp_path,
                           topology=str(topo))
    assert counters[1]["sent"] >= 35 and counters[1]["acked"] == 0
    assert counters[2]["received"] == counters[1]["sent"]
    assert per_mote(report)[2]["acks_sent"] == per_mote(report)[2]["frames_heard"]


def test_only_the_addressee_acks(images, tmp_path):
    """Mote 3 overhears mote 1's unicasts to mote 2 and sends no ack; nobody
    acks a broadcast."""
    report, counters = net(["1=%s" % images["unicast"], "2=%s" % images["listen"],
                            "3=%s" % images["listen"], "4=%s" % images["plain"]], 12, tmp_path,
                           boot_spread=0.5)
    model = per_mote(report)
    assert model[3]["acks_sent"] == 0
    assert model[2]["acks_sent"] >= counters[1]["acked"] >= 0.9 * counters[1]["sent"]
    # Mote 2 acks mote 1's unicasts, never mote 4's broadcasts.
    assert model[2]["acks_sent"] <= model[1]["frames_sent"]
    assert model[1]["acks_sent"] == 0 and model[4]["acks_sent"] == 0


def test_unicast_not_acked_when_the_receiver_is_absent(images, tmp_path):
    _, counters = net(["1=%s" % images["unicast"]], 12, tmp_path)
    assert counters[1]["sent"] >= 35 and counters[1]["acked"] == 0


def test_unicast_not_acked_out_of_range(images, tmp_path):
    """Mote 2 hears nothing of mote 1 (only the link 2 -> 1 exists)."""
    topo = tmp_path / "topo.txt"
    topo.write_text("gain 2 1 -60\n")
    _, counters = net(["1=%s" % images["unicast"], "2=%s" % images["listen"]], 12, tmp_path,
                      topology=str(topo))
    assert counters[1]["sent"] >= 35 and counters[1]["acked"] == 0
    assert counters[2]["received"] == 0


# --- collisions, loss --------------------------------------------------------------------

def collision_run(images, sender, tmp_path):
    """Motes 1 and 2 boot together, so their timers fire in the same cycle
    every 250 ms; mote 3 only listens."""
    report, counters = net(["1-2=%s" % images[sender], "3=%s" % images["listen"]], 12, tmp_path,
                           boot_spread=0)
    sent = counters[1]["sent"] + counters[2]["sent"]
    return counters[3]["received"] / sent, per_mote(report)[3]


def test_without_csma_simultaneous_frames_collide(images, tmp_path):
    share, listener = collision_run(images, "no_cca", tmp_path)
    assert share <= 0.05
    assert listener["frames_missed_collision"] >= 60


def test_with_csma_both_get_through(images, tmp_path):
    share, listener = collision_run(images, "plain", tmp_path)
    # Two backoffs drawn within a byte or so of each other still collide (the
    # radio takes 0.7 byte times to turn to transmit): about 1 period in 10.
    assert share >= 0.85
    assert listener["frames_missed_collision"] <= 0.15 * listener["frames_heard"] + 2


def test_loss_on_every_link_delivers_70_percent(images, tmp_path):
    report, counters = net(["1=%s" % images["limit"], "2=%s" % images["listen"]], SECONDS, tmp_path,
                           loss=0.3, seed=3)
    n = counters[1]["sent"]
    delivered = counters[2]["received"] / n
    bound = 4 * (0.3 * 0.7 / n) ** 0.5
    assert abs(delivered - 0.7) <= bound, (delivered, bound)
    assert per_mote(report)[2]["frames_missed_loss"] == n - counters[2]["received"]


# --- against the packet simulator ---------------------------------------------------------

def test_same_workload_as_the_packet_simulator(images, tmp_path):
    """Six RadioCounter motes, all in range, motes booted within the first
    second: sent and received agree within 5 % between the two simulators."""
    _, chip_counters = net(["1-6=%s" % images["limit"]], SECONDS, tmp_path, boot_spread=1.0)
    sim_dir = simrun.build(APP, {"BUILDDIR": "build/limit", "CFLAGS": "-DRADIO_COUNT_LIMIT=%d" % LIMIT})
    serial_dir = tmp_path / "packet"
    serial_dir.mkdir()
    simrun.batch(sim_dir, motes=6, seconds=SECONDS, seed=1, boot_spread=1.0, serial_dir=str(serial_dir))
    cls = messages.load(HEADER, "radio_count_report")
    packet = []
    for m in range(6):
        records, _ = dump.decode_stream((serial_dir / ("mote-%d.bin" % m)).read_bytes(), cls)
        packet.append(records[-1])
    chip_sent = sum(c["sent"] for c in chip_counters.values())
    chip_received = sum(c["received"] for c in chip_counters.values())
    packet_sent = sum(c["sent"] for c in packet)
    packet_received = sum(c["received"] for c in packet)
    assert abs(chip_sent - packet_sent) <= 0.05 * packet_sent
    assert abs(chip_received - packet_received) <= 0.05 * packet_received, (chip_received, packet_received)


# --- the image itself ---------------------------------------------------------------------

def test_radio_counter_sleeps_in_idle_while_listening(images, tmp_path):
    report, _ = net(["1-2=%s" % images["plain"]], 5, tmp_path, reports=False, boot_spread=0.5)
    for m in report["per_mote"]:
        # A listening CC1000 interrupts the MCU every radio byte (2,400 a
        # second); between them the MCU sleeps in IDLE, never deeper, since
        # the SPI port must stay clocked.
        assert m["cpu_idle_cycles"] > 0.8 * m["cycles"]
        assert m["cpu_power_save_cycles"] == 0 and m["cpu_power_down_cycles"] == 0
        assert 0.01 < m["cpu_duty_cycle"] < 0.2
        assert m["radio_rx_cycles"] > 0.9 * m["cycles"]
        assert 0 < m["stack_max_bytes"] < 400
        assert m["radio_calibrations"] == 2
        assert abs(m["radio_rx_frequency_hz"] - 434845000) < 1000


# --- SplitControl and AMSend semantics, on both targets -----------------------------------

# TestRadioControl's steps (apps/tests/TestRadioControl/TestRadioControlC.nc) and
# what TEP 115 and TEP 116 expect of each: error_t values of TinyError.h.
SUCCESS, ESIZE, EOFF, EBUSY, EALREADY = 0, 2, 4, 5, 9
EXPECTED_STEPS = [EOFF, SUCCESS, EBUSY, EBUSY, SUCCESS, EALREADY, ESIZE, SUCCESS, EBUSY, EBUSY,
                  SUCCESS, SUCCESS, EBUSY, SUCCESS, EALREADY, SUCCESS, SUCCESS]


def control_steps(capture):
    records, stats = dump.decode_stream(capture)
    assert records and stats.bad_crc == 0
    payload = bytes.fromhex(records[-1]["payload"])
    return list(payload[1:1 + payload[0]])


def test_split_control_and_send_semantics_on_the_mica2(tmp_path):
    elf = m2.build_mica2("tests/TestRadioControl").elf
    serial_dir = tmp_path / "serial"
    report = chip.run(["1=%s" % elf], 1.2, serial_dir=str(serial_dir))
    assert report["exit_status"] == 0
    assert control_steps((serial_dir / "mote-1.bin").read_bytes()) == EXPECTED_STEPS
    # It ends as it should: the radio on and listening.
    assert report["per_mote"][0]["radio_registers"].startswith("00=11")


def test_split_control_and_send_semantics_in_the_simulator(tmp_path):
    sim_dir = simrun.build("tests/TestRadioControl")
    simrun.batch(sim_dir, motes=1, seconds=1.2, serial_dir=str(tmp_path))
    assert control_steps((tmp_path / "mote-0.bin").read_bytes()) == EXPECTED_STEPS


# --- tuning ------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def tuned():
    return {
        "868": build("manual-868", "-DCC1K_MANUAL_FREQ=868000000"),
        "315": build("manual-315", "-DCC1K_MANUAL_FREQ=315000000"),
        "914": build("preset-914", "-DCC1K_DEFAULT_FREQ=CC1K_914_077_MHZ"),
    }


# The receiver's LO sits on half steps of the reference (f_ref / 2 = 7.3728 MHz
# / REFDIV), and at 315 MHz only the coarse references 12-14 give frequency
# words the synthesizer takes: the best there is 179 kHz from 315.000 MHz
# (TinyOS's own 315 MHz preset, 315.179, is that channel).
@pytest.mark.parametrize("band,hz,within", [("868", 868000000, 5000), ("914", 914077000, 5000),
                                            ("315", 315000000, 200000)])
def test_tuned_motes_hear_each_other_on_their_channel(images, tuned, tmp_path, band, hz, within):
    report, _ = net(["1-2=%s" % tuned[band]], 3, tmp_path, reports=False, boot_spread=0.5)
    for m in report["per_mote"]:
        # Near the wanted channel, both tones centred on the one tuned.
        assert abs(m["radio_rx_frequency_hz"] - hz) < within, m["radio_rx_frequency_hz"]
        assert abs(m["radio_tx_frequency_hz"] - m["radio_rx_frequency_hz"]) < 2000
        assert m["radio_calibrations"] == 2
        assert m["frames_heard"] >= 8
        # Both synthesizer words within the range the chip takes.
        regs = dict(kv.split("=") for kv in m["radio_registers"].split())
        for first in ("01", "04"):
            word = int("".join(regs["%02x" % (int(first, 16) + i)] for i in range(3)), 16)
            assert 4194304 <= word <= 16751615, (first, word)
    # A mote on 434.845 MHz hears none of it.
    report, _ = net(["1=%s" % tuned[band], "2=%s" % images["listen"]], 3, tmp_path, reports=False)
    assert per_mote(report)[2]["frames_heard"] == 0 and per_mote(report)[1]["frames_sent"] >= 8
