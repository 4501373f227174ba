"""Helpers for the Mica2 tests: building firmware and the simavr harness,
running firmware in it, and a small TEP 113 decoder for what comes out of UART0.

UART0 captures are decoded with the project's own TEP 113 codec
(tools/tinyos/serial.py), the one the dump tool uses.
"""

import os
import re
import subprocess

from drl import paths
from tinyos import serial

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
APPS = os.path.join(ROOT, "apps")
HARNESS_DIR = os.path.join(ROOT, "platforms", "mica2", "simavr")
HARNESS = os.path.join(HARNESS_DIR, "build", "mica2-run")
TOS_SET_SYMBOLS = os.path.join(ROOT, "scripts", "tos-set-symbols")

CPU_HZ = 7372800
CYCLES_PER_JIFFY = CPU_HZ // 32768          # one 32.768 kHz tick: 225 cycles
CYCLES_PER_BINARY_MS = CPU_HZ // 1024       # one TMilli tick: 7200 cycles



def run(cmd, cwd=None, env=None):
    full_env = dict(os.environ)
    if env:
        full_env.update(env)
    return subprocess.run(cmd, cwd=cwd, env=full_env, capture_output=True, text=True)


def run_make(args, cwd=None, env=None):
    """`make ARGS` in cwd under the tools' build lock: tests run in parallel
    (pytest -n) and builds share directories, as every tool's builds do."""
    with paths.build_lock():
        return run(["make"] + list(args), cwd=cwd, env=env)


def make(app, *goals, env=None):
    """Runs make in apps/<app>; returns the CompletedProcess."""
    return run_make(goals, cwd=os.path.join(APPS, app), env=env)


class Build:
    def __init__(self, app, done, builddir):
        self.stdout = done.stdout
        self.stderr = done.stderr
        self.elf = os.path.join(APPS, app, builddir, "mica2", "main.exe")


def build_mica2(app, builddir=None, cflags=""):
    """`make mica2` in apps/<app> (into its BUILDDIR, with CFLAGS, when given):
    its output, and where main.exe is."""
    words = ["BUILDDIR=" + builddir] if builddir else []
    if cflags:
        words.append("CFLAGS=" + cflags)
    done = make(app, "mica2", *words)
    if done.returncode != 0:
        raise RuntimeError("make mica2 %s in apps/%s failed:\n%s%s"
                           % (" ".join(words), app, done.stdout, done.stderr))
    return Build(app, done, builddir or "build")


def build_harness():
    done = run_make([], cwd=HARNESS_DIR)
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


# --- TEP 113, through the project's codec (tools/tinyos/serial.py) -------------------

def parse_motes(stdout):
    """{id: {name: value}} of a harness's `mote ID NAME: VALUE` lines."""
    motes = {}
    for line in stdout.splitlines():
        key, _, value = line.partition(": ")
        m = re.fullmatch(r"mote (\d+) (.+)", key)
        if m:
            motes.setdefault(int(m.group(1)), {})[m.group(2)] = value
    return motes


def decode_stream(stream):
    """Every good AM frame in a UART capture, as (cycle of its opening flag, dict).

    stream is a sequence of bytes, or of (cycle, byte) pairs as the harness
    reports them. A corrupt frame raises, naming what the decoder counted.
    """
    items = [item if isinstance(item, tuple) else (None, item) for item in stream]
    decoder = serial.FrameDecoder()
    frames = decoder.feed(bytes(b for _, b in items))
    stats = decoder.stats
    if stats.bad_crc or stats.bad_escape or stats.too_short or stats.unknown_protocol:
        raise serial_error(stats)
    out = []
    for f in frames:
        am = serial.parse_am(f)
        out.append((items[f.offset][0], {"dest": am.dest, "src": am.src, "length": am.length,
                                         "group": am.group, "type": am.type, "payload": am.payload}))
    return out


def serial_error(stats):
    return ValueError("corrupt serial frames: %d bad CRC, %d bad escape, %d too short, "
                      "%d unknown protocol" % (stats.bad_crc, stats.bad_escape, stats.too_short,
                                               stats.unknown_protocol))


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
