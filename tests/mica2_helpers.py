"""Helpers for the Mica2 tests: building firmware and the simavr harness,
running firmware in it, and a small TEP 113 decoder for what comes out of UART0.

The decoder is a stand-in until the tests use the project's serial codec; it
knows only the mote-to-PC data frame the serial stack sends:

    7E | 45 | 00 | dest src len group type (7 bytes, big-endian) | payload
       | CRC lo | CRC hi | 7E

with 0x7D escapes (the next byte XOR 0x20) and CRC-16/XMODEM (poly 0x1021,
init 0) over the unescaped bytes between the flags, without the CRC itself.
"""

import os
import re
import subprocess

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
APPS = os.path.join(ROOT, "apps")
HARNESS_DIR = os.path.join(ROOT, "platforms", "mica2", "simavr")
HARNESS = os.path.join(HARNESS_DIR, "build", "mica2-run")
TOS_SET_SYMBOLS = os.path.join(ROOT, "scripts", "tos-set-symbols")

CPU_HZ = 7372800
CYCLES_PER_JIFFY = CPU_HZ // 32768          # one 32.768 kHz tick: 225 cycles
CYCLES_PER_BINARY_MS = CPU_HZ // 1024       # one TMilli tick: 7200 cycles

HDLC_FLAG = 0x7E
HDLC_ESCAPE = 0x7D
PROTO_PACKET_NOACK = 0x45
DISPATCH_AM = 0x00


def run(cmd, cwd=None, env=None):
    full_env = dict(os.environ)
    if env:
        full_env.update(env)
    return subprocess.run(cmd, cwd=cwd, env=full_env, capture_output=True, text=True)


def make(app, *goals, env=None):
    """Runs make in apps/<app>; returns the CompletedProcess."""
    return run(["make"] + list(goals), cwd=os.path.join(APPS, app), env=env)


class Build:
    def __init__(self, app, done):
        self.stdout = done.stdout
        self.stderr = done.stderr
        self.elf = os.path.join(APPS, app, "build", "mica2", "main.exe")


def build_mica2(app):
    """`make mica2` in apps/<app>: its output, and where main.exe is."""
    done = make(app, "mica2")
    if done.returncode != 0:
        raise RuntimeError("make mica2 in apps/%s failed:\n%s%s" % (app, done.stdout, done.stderr))
    return Build(app, done)


def build_harness():
    done = run(["make"], cwd=HARNESS_DIR)
    if done.returncode != 0:
        raise RuntimeError("building mica2-run failed:\n%s%s" % (done.stdout, done.stderr))
    return HARNESS


def rom_ram(make_output):
    """The ROM and RAM byte counts `make mica2` printed."""
    rom = re.search(r"^\s*(\d+) bytes in ROM$", make_output, re.M)
    ram = re.search(r"^\s*(\d+) bytes in RAM$", make_output, re.M)
    if not rom or not ram:
        raise AssertionError("no ROM/RAM sizes in:\n" + make_output)
    return int(rom.group(1)), int(ram.group(1))


class Run:
    """One harness run: the report, LED changes and UART bytes."""

    def __init__(self, stdout):
        self.report = {}
        self.leds = []      # (cycle, led index, lit)
        self.uart = []      # (cycle, byte)
        for line in stdout.splitlines():
            name, _, value = line.partition(": ")
            if name == "led":
                cycle, led, state = value.split()
                self.leds.append((int(cycle), int(led), state == "on"))
            elif name == "uart":
                cycle, byte = value.split()
                self.uart.append((int(cycle), int(byte, 16)))
            elif name:
                self.report[name] = value

    def led_changes(self, led):
        return [(cycle, lit) for cycle, index, lit in self.leds if index == led]


def run_firmware(elf, cycles, uart_input=None):
    """Runs elf for `cycles` CPU cycles with UART bytes and LED changes listed;
    uart_input is a file of bytes for UART0's receiver."""
    extra = ["--uart-input", uart_input] if uart_input else []
    done = run([HARNESS, "--cycles", str(cycles), "--uart", "-", "--uart-cycles"] + extra + [elf])
    if done.returncode != 0:
        raise RuntimeError("mica2-run %s failed (%d):\n%s%s"
                           % (elf, done.returncode, done.stdout, done.stderr))
    return Run(done.stdout)


# --- TEP 113 -------------------------------------------------------------------------

def crc16_xmodem(data, crc=0):
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def hdlc_frames(stream):
    """Splits a byte stream at 0x7E flags and undoes the escapes.

    stream is a sequence of bytes, or of (cycle, byte) pairs; yields
    (cycle of the opening flag or None, unescaped frame bytes) for every
    non-empty run between two flags. Bytes before the first flag are dropped.
    """
    frame = None
    start = None
    escaped = False
    for item in stream:
        cycle, b = item if isinstance(item, tuple) else (None, item)
        if b == HDLC_FLAG:
            if frame:
                yield start, bytes(frame)
            frame = bytearray()
            start = cycle
            escaped = False
        elif frame is None:
            continue
        elif b == HDLC_ESCAPE:
            escaped = True
        else:
            frame.append(b ^ 0x20 if escaped else b)
            escaped = False


class FrameError(ValueError):
    pass


def decode_frame(frame):
    """A mote-to-PC serial AM frame (unescaped, without flags) as a dict."""
    if len(frame) < 2 + 7 + 2:
        raise FrameError("frame too short: %s" % frame.hex())
    body, crc = frame[:-2], frame[-2] | frame[-1] << 8
    if crc16_xmodem(body) != crc:
        raise FrameError("bad CRC %04x (computed %04x) in %s" % (crc, crc16_xmodem(body), frame.hex()))
    proto, dispatch, header, payload = body[0], body[1], body[2:9], body[9:]
    if proto != PROTO_PACKET_NOACK or dispatch != DISPATCH_AM:
        raise FrameError("not an AM data frame: protocol %02x dispatch %02x" % (proto, dispatch))
    message = {
        "dest": header[0] << 8 | header[1],
        "src": header[2] << 8 | header[3],
        "length": header[4],
        "group": header[5],
        "type": header[6],
        "payload": bytes(payload),
    }
    if message["length"] != len(payload):
        raise FrameError("length %d but %d payload bytes" % (message["length"], len(payload)))
    return message


def hdlc_encode(body):
    """A whole frame for the wire: body, its CRC (low byte first), escapes, flags."""
    crc = crc16_xmodem(body)
    out = bytearray([HDLC_FLAG])
    for b in bytes(body) + bytes([crc & 0xFF, crc >> 8]):
        if b in (HDLC_FLAG, HDLC_ESCAPE):
            out += bytes([HDLC_ESCAPE, b ^ 0x20])
        else:
            out.append(b)
    out.append(HDLC_FLAG)
    return bytes(out)


def decode_stream(stream):
    """Every frame in a UART capture: a list of (cycle, message dict)."""
    return [(cycle, decode_frame(frame)) for cycle, frame in hdlc_frames(stream)]


# --- S-records -----------------------------------------------------------------------

def srec_image(path):
    """address -> byte for the data records (S1/S2/S3) of an S-record file."""
    image = {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line.startswith("S") or line[1] not in "123":
                continue
            raw = bytes.fromhex(line[2:])
            if sum(raw) & 0xFF != 0xFF:
                raise ValueError("bad S-record checksum: " + line)
            width = {"1": 2, "2": 3, "3": 4}[line[1]]
            addr = int.from_bytes(raw[1:1 + width], "big")
            for i, b in enumerate(raw[1 + width:-1]):
                image[addr + i] = b
    return image


def section_lma(elf, name):
    """(LMA, VMA) of a section, from avr-objdump -h."""
    out = run(["avr-objdump", "-h", elf]).stdout
    for line in out.splitlines():
        fields = line.split()
        if len(fields) >= 7 and fields[1] == name:
            return int(fields[4], 16), int(fields[3], 16)
    raise KeyError(name)


def symbol_address(elf, name):
    out = run(["avr-nm", elf]).stdout
    for line in out.splitlines():
        fields = line.split()
        if len(fields) == 3 and fields[2] == name:
            return int(fields[0], 16)
    raise KeyError(name)
