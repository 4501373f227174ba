"""The Mica2 platform on simavr: Blink's LED timing, SerialCounter's UART0
frames, the build's size report, node-id installs and the harness's usage.

Times are CPU cycles at 7.3728 MHz: a binary millisecond (1/1024 s) is 7200
cycles, and one tick of the 32.768 kHz crystal that clocks the timers is 225.
"""

import os
import stat

import pytest

import mica2_helpers as m2
from tinyos import serial

BLINK_PERIODS = {0: 250, 1: 500, 2: 1000}        # binary ms, per LED
SERIAL_COUNTER_PERIOD_MS = 100
AM_SERIAL_COUNTER_MSG = 9


@pytest.fixture(scope="module")
def harness():
    return m2.build_harness()


@pytest.fixture(scope="module")
def blink():
    return m2.build_mica2("Blink")


@pytest.fixture(scope="module")
def serial_counter():
    return m2.build_mica2("tests/SerialCounter")


@pytest.fixture(scope="module")
def blink_run(harness, blink):
    elf = blink.elf
    # Four periods of the slowest LED, and a little more.
    return m2.run_firmware(elf, 4 * 1000 * m2.CYCLES_PER_BINARY_MS + 500000)


@pytest.fixture(scope="module")
def counter_run(harness, serial_counter):
    elf = serial_counter.elf
    # About 138 messages: enough for counter values 0x7D and 0x7E, which
    # the framing must escape.
    return m2.run_firmware(elf, 100000000)


# --- build -------------------------------------------------------------------------

@pytest.mark.parametrize("app", ["Blink", "tests/SerialCounter"])
def test_build_reports_rom_and_ram(app, blink, serial_counter):
    build = {"Blink": blink, "tests/SerialCounter": serial_counter}[app]
    elf = build.elf
    rom, ram = m2.rom_ram(build.stdout)
    assert 0 < rom < 128 * 1024
    assert 0 < ram < 4 * 1024
    sizes = {}
    for line in m2.run(["avr-size", "-A", elf]).stdout.splitlines():
        fields = line.split()
        if len(fields) == 3 and fields[0].startswith("."):
            sizes[fields[0]] = int(fields[1])
    assert rom == sizes[".text"] + sizes[".data"]
    assert ram == sizes[".data"] + sizes.get(".bss", 0)
    build = os.path.dirname(elf)
    for name in ("main.exe", "main.srec", "main.ihex"):
        assert os.path.getsize(os.path.join(build, name)) > 0
    with open(elf, "rb") as f:
        assert f.read(4) == b"\x7fELF"


def test_build_has_no_warnings(blink, serial_counter):
    for build in (blink, serial_counter):
        assert "warning" not in build.stderr, build.stderr


# --- Blink -------------------------------------------------------------------------

def test_blink_runs_without_halting(blink_run):
    assert blink_run.report["stop"] == "limit"
    assert blink_run.report["uart_bytes"] == "0"


@pytest.mark.parametrize("led", [0, 1, 2])
def test_blink_led_periods(blink_run, led):
    period = BLINK_PERIODS[led] * m2.CYCLES_PER_BINARY_MS
    changes = blink_run.led_changes(led)
    # LedsP turns every LED off at boot, then the timer toggles it.
    boot, toggles = changes[0], changes[1:]
    assert boot[1] is False and boot[0] < 20000
    assert len(toggles) >= 4 * 1000 // BLINK_PERIODS[led]
    assert [lit for _, lit in toggles] == [i % 2 == 0 for i in range(len(toggles))]
    # The timers start right after boot, at time 0 of the 1024 Hz counter.
    assert period <= toggles[0][0] <= period + 20000
    gaps = [b[0] - a[0] for a, b in zip(toggles, toggles[1:])]
    for gap in gaps:
        assert abs(gap - period) <= m2.CYCLES_PER_JIFFY, gaps


def test_blink_counts_in_binary(blink_run):
    """After the n-th 250 ms tick the LEDs show n: Led0 bit 0, Led1 bit 1, Led2 bit 2."""
    lit = [False, False, False]
    ticks = 0
    events = sorted(blink_run.leds)
    for i, (cycle, led, state) in enumerate(events):
        lit[led] = state
        later = events[i + 1][0] if i + 1 < len(events) else None
        if later is not None and later - cycle < m2.CYCLES_PER_BINARY_MS:
            continue        # the LEDs of one tick change a few cycles apart
        if cycle < 20000:
            continue        # boot
        ticks += 1
        assert lit == [bool(ticks & 1), bool(ticks & 2), bool(ticks & 4)], (cycle, lit)
    assert ticks >= 16


# --- SerialCounter -----------------------------------------------------------------

def test_serial_counter_frames_count_up(counter_run):
    assert counter_run.report["stop"] == "limit"
    assert int(counter_run.report["uart_bytes"]) == len(counter_run.uart)
    frames = m2.decode_stream(counter_run.uart)
    assert len(frames) >= 130
    counters = []
    for _, msg in frames:
        assert msg["dest"] == 0xFFFF
        assert msg["src"] == 1           # TOS_AM_ADDRESS, not patched, set by the app
        assert msg["group"] == 0x22
        assert msg["type"] == AM_SERIAL_COUNTER_MSG
        assert msg["length"] == 2
        counters.append(msg["payload"][0] << 8 | msg["payload"][1])
    assert counters == list(range(len(counters)))


def test_serial_counter_escapes_flag_bytes(counter_run):
    raw = [b for _, b in counter_run.uart]
    # Counter 0x7D and 0x7E went out escaped, and no frame lost its sync.
    assert raw.count(0x7D) >= 2
    payloads = [msg["payload"] for _, msg in m2.decode_stream(raw)]
    assert b"\x00\x7d" in payloads and b"\x00\x7e" in payloads


def test_serial_counter_period(counter_run):
    starts = [cycle for cycle, _ in m2.decode_stream(counter_run.uart)]
    period = SERIAL_COUNTER_PERIOD_MS * m2.CYCLES_PER_BINARY_MS
    gaps = [b - a for a, b in zip(starts, starts[1:])]
    for gap in gaps:
        assert abs(gap - period) <= m2.CYCLES_PER_JIFFY, gaps


def test_serial_counter_with_patched_address(harness, serial_counter, tmp_path):
    elf = serial_counter.elf
    patched = str(tmp_path / "main-0x1234.exe")
    done = m2.run([m2.TOS_SET_SYMBOLS, "--format", "elf", elf, patched,
                   "ActiveMessageAddressC__addr=0x1234"])
    assert done.returncode == 0, done.stderr
    frames = m2.decode_stream(m2.run_firmware(patched, 3000000).uart)
    assert frames and all(msg["src"] == 0x1234 for _, msg in frames)


def test_serial_counter_builds_for_the_simulator():
    done = m2.make("tests/SerialCounter", "sim")
    assert done.returncode == 0, done.stderr
    assert os.path.exists(os.path.join(m2.APPS, "tests", "SerialCounter", "build", "sim", "simapp"))


# --- serial receive ------------------------------------------------------------------

ECHO_APP = {
    "Makefile": "COMPONENT=EchoAppC\ninclude %s/support/make/Makerules\n" % m2.ROOT,
    "EchoAppC.nc": """
configuration EchoAppC { }
implementation {
  components MainC, EchoC, SerialActiveMessageC;
  components new SerialAMSenderC(6), new SerialAMReceiverC(6);
  EchoC.Boot -> MainC;
  EchoC.SerialControl -> SerialActiveMessageC;
  EchoC.AMSend -> SerialAMSenderC;
  EchoC.Receive -> SerialAMReceiverC;
}
""",
    "EchoC.nc": """
module EchoC {
  uses interface Boot;
  uses interface SplitControl as SerialControl;
  uses interface AMSend;
  uses interface Receive;
}
implementation {
  message_t echo;
  bool busy;
  event void Boot.booted() { call SerialControl.start(); }
  event void SerialControl.startDone(error_t err) { }
  event void SerialControl.stopDone(error_t err) { }
  event message_t* Receive.receive(message_t* msg, void* payload, uint8_t len) {
    if (!busy) {
      memcpy(call AMSend.getPayload(&echo, len), payload, len);
      busy = call AMSend.send(AM_BROADCAST_ADDR, &echo, len) == SUCCESS;
    }
    return msg;
  }
  event void AMSend.sendDone(message_t* msg, error_t err) { busy = FALSE; }
}
""",
}


def test_serial_receive_ack_and_echo(harness, tmp_path):
    """Bytes into UART0 reach the serial stack: a 0x44 frame is acked, and both
    frames, one with escaped bytes, one after line noise, are echoed."""
    app = tmp_path / "Echo"
    app.mkdir()
    for name, text in ECHO_APP.items():
        (app / name).write_text(text)
    done = m2.run_make(["mica2"], cwd=str(app))
    assert done.returncode == 0, done.stderr
    header = bytes.fromhex("ffff0001") + bytes([4, 0x22, 6])
    first = serial.frame(bytes([0x44, 5, 0]) + header + bytes([1, 2, 0x7E, 0x7D]))
    second = serial.frame(bytes([0x45, 0]) + bytes.fromhex("ffff0001") + bytes([1, 0x22, 6, 0x0B]))
    feed = tmp_path / "in.bin"
    feed.write_bytes(first + bytes(60) + second)
    result = m2.run_firmware(str(app / "build" / "mica2" / "main.exe"), 3000000, str(feed))
    assert result.report["uart_input_bytes"] == str(len(first) + 60 + len(second))
    out = bytes(b for _, b in result.uart)
    # The ack for sequence number 5 comes first, then the two echoes.
    assert out.startswith(bytes.fromhex("7e43053a087e"))
    echoes = m2.decode_stream(result.uart[6:])
    assert [msg["payload"] for _, msg in echoes] == [bytes([1, 2, 0x7E, 0x7D]), b"\x0b"]
    # Source and group stay as the echo buffer holds them (zero): the serial
    # stack stamps neither, as in TinyOS 2.1.2.
    assert all((msg["src"], msg["group"], msg["type"]) == (0, 0, 6) for _, msg in echoes)


# --- install -----------------------------------------------------------------------

def one_line_error(done):
    lines = done.stderr.strip().splitlines()
    assert done.returncode != 0
    assert len(lines) == 1, done.stderr
    return lines[0]


def test_install_without_id_fails():
    assert "install" in one_line_error(m2.make("tests/SerialCounter", "mica2", "install"))
    assert "node id" in one_line_error(m2.make("tests/SerialCounter", "mica2", "install,"))


def test_install_without_port_fails():
    assert "mib510" in one_line_error(m2.make("tests/SerialCounter", "mica2", "install,5"))


@pytest.mark.parametrize("bad", ["65536", "abc", "-1"])
def test_install_with_bad_id_fails(bad):
    error = one_line_error(m2.make("tests/SerialCounter", "mica2", "install," + bad,
                                   "mib510,/dev/null"))
    assert "16-bit" in error


def test_reinstall_patches_the_id(serial_counter, tmp_path):
    elf = serial_counter.elf
    log = tmp_path / "avrdude.log"
    copy = tmp_path / "flash.srec"
    fake = tmp_path / "avrdude"
    fake.write_text("#!/bin/sh\n"
                    "echo \"$@\" > %s\n"
                    "for a in \"$@\"; do case \"$a\" in flash:w:*) f=${a#flash:w:}; "
                    "cp \"${f%%:a}\" %s;; esac; done\n" % (log, copy))
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    done = m2.make("tests/SerialCounter", "mica2", "reinstall,0x0102", "mib510,/dev/ttyUSB7",
                   env={"AVRDUDE": str(fake)})
    assert done.returncode == 0, done.stderr
    args = log.read_text().split()
    assert args[:4] == ["-cmib510", "-P/dev/ttyUSB7", "-pm128", "-U"]
    assert "hfuse:w:0xd9:m" in args and "efuse:w:0xff:m" in args
    assert args[-1].startswith("flash:w:") and args[-1].endswith("main.srec.out-0x0102:a")
    # The temporary image is gone; the copy holds the id in .data's flash image.
    build = os.path.join(m2.APPS, "tests", "SerialCounter", "build", "mica2")
    assert not os.path.exists(os.path.join(build, "main.srec.out-0x0102"))
    image = m2.srec_image(str(copy))
    lma, vma = m2.section_lma(elf, ".data")
    where = lma + m2.symbol_address(elf, "ActiveMessageAddressC__addr") - vma
    assert (image[where], image[where + 1]) == (0x02, 0x01)      # little-endian
    original = m2.srec_image(os.path.join(build, "main.srec"))
    assert (original[where], original[where + 1]) == (0x01, 0x00)


def test_tos_set_symbols_errors(serial_counter, tmp_path):
    elf = serial_counter.elf
    out = str(tmp_path / "x.srec")
    missing = m2.run([m2.TOS_SET_SYMBOLS, elf, out, "NoSuchSymbol=1"])
    assert missing.returncode == 1 and "NoSuchSymbol" in missing.stderr
    assert not os.path.exists(out)
    optional = m2.run([m2.TOS_SET_SYMBOLS, elf, out, "NoSuchSymbol?=1"])
    assert optional.returncode == 0 and os.path.exists(out)
    big = m2.run([m2.TOS_SET_SYMBOLS, elf, out, "TOS_NODE_ID=70000"])
    assert big.returncode == 1 and "16-bit" in big.stderr


# --- harness and decoder -------------------------------------------------------------

def test_harness_usage_errors(harness):
    for args in ([], ["--bogus", "x.elf"], ["--cycles", "ten", "x.elf"], ["a.elf", "b.elf"]):
        done = m2.run([harness] + args)
        assert done.returncode == 2, args
        assert len(done.stderr.strip().splitlines()) == 1, done.stderr


def test_harness_rejects_non_avr_files(harness):
    done = m2.run([harness, harness])
    assert done.returncode == 1 and "not for the AVR" in done.stderr


def test_capture_decoding_names_corrupt_frames():
    raw = bytearray(bytes.fromhex("7e4500ffff00010222060102" "7faf7e"))
    [(_, msg)] = m2.decode_stream(bytes(raw))
    assert msg == {"dest": 0xFFFF, "src": 1, "length": 2, "group": 0x22, "type": 6,
                   "payload": b"\x01\x02"}
    raw[-2] ^= 1
    with pytest.raises(ValueError, match="1 bad CRC"):
        m2.decode_stream(bytes(raw))


# --- sleep modes ---------------------------------------------------------------------

def test_blink_sleeps_in_power_save(blink_run):
    """Only Timer0, on the 32 kHz crystal, can wake Blink: McuSleepC picks
    power-save (simavr's reset state has a UART on, which would mean IDLE;
    the harness resets it as the chip does)."""
    r = blink_run.report
    cycles = int(r["cycles"])
    assert int(r["cpu_power_save_cycles"]) > 0.99 * cycles
    assert int(r["cpu_idle_cycles"]) == 0
    assert 0 < int(r["cpu_active_cycles"]) < 0.01 * cycles


def test_serial_counter_sleeps_in_idle(counter_run):
    """With the UART's receiver on, the MCU may only idle between bytes."""
    r = counter_run.report
    cycles = int(r["cycles"])
    assert int(r["cpu_idle_cycles"]) > 0.95 * cycles
    assert int(r["cpu_power_save_cycles"]) == 0
