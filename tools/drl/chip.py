"""Chip-level simulation of Mica2 motes: the mica2-net harness (simavr, one
ATmega128 per mote running its firmware image, a CC1000 model on its pins,
a bit-level channel between the radios) run from Python.

run() builds the harness if needed, runs it and returns its JSON report;
serial_reports() decodes each mote's UART0 capture through the nx_structs of
the application's headers when the image is an application's build
(apps/<App>/build/mica2/main.exe); summary_lines() is what `lightgrid chip`
prints; bench() measures simulated seconds per wall second.
"""

import glob
import json
import os
import re
import statistics
import subprocess
import tempfile

from . import dump, messages, paths

HARNESS_DIR = os.path.join(paths.ROOT, "platforms", "mica2", "simavr")
HARNESS = os.path.join(HARNESS_DIR, "build", "mica2-net")
TEST_FIRMWARE_DIR = os.path.join(paths.ROOT, "tests", "c", "avr")
CPU_HZ = 7372800
CPU_MODES = ("active", "idle", "adc_noise_reduction", "power_down", "power_save", "standby",
             "extended_standby")
RADIO_MODES = ("power_down", "crystal", "bias", "rx", "tx")


class ChipError(RuntimeError):
    pass


def _make(directory, what, goal=None):
    try:
        done = subprocess.run(["make", "-s", "-C", directory] + ([goal] if goal else []),
                              capture_output=True, text=True)
    except FileNotFoundError:
        raise ChipError("cannot run make: not installed?")
    if done.returncode != 0:
        lines = (done.stderr.strip() or done.stdout.strip() or "no output").splitlines()
        raise ChipError("building %s failed: %s" % (what, lines[-1]))


def build():
    """make in platforms/mica2/simavr; the path of mica2-net."""
    _make(HARNESS_DIR, "mica2-net")
    return HARNESS


def build_test_firmware():
    """The bare-C CC1000 test firmware of tests/c/avr, by role (see its Makefile)."""
    _make(TEST_FIRMWARE_DIR, "the CC1000 test firmware")
    return {os.path.basename(elf)[len("cc1000_"):-len(".elf")]: elf
            for elf in sorted(glob.glob(os.path.join(TEST_FIRMWARE_DIR, "build", "cc1000_*.elf")))}


def run(motes, seconds, topology=None, loss=None, seed=1, serial_dir=None, spi_trace=None,
        boot_spread=None, timing=False):
    """Runs mica2-net with motes ["ID[-ID]=IMAGE", ...] (each booting at a
    random time within boot_spread seconds; all at cycle 0 by default);
    returns its report (a dict, with "per_mote" a list), "exit_status" (1
    when a mote crashed), "errors" (its stderr lines) and, with timing,
    "wall_seconds" as the harness measured it. Input errors raise ChipError
    with the harness's one-line message."""
    cmd = [build()]
    for spec in motes:
        cmd += ["--mote", spec]
    cmd += ["--seconds", repr(float(seconds)), "--seed", str(seed), "--json"]
    if topology:
        cmd += ["--topology", topology]
    if loss is not None:
        cmd += ["--loss", repr(float(loss))]
    if serial_dir:
        cmd += ["--serial-dir", serial_dir]
    if spi_trace:
        cmd += ["--spi-trace", spi_trace]
    if boot_spread is not None:
        cmd += ["--boot-spread", repr(float(boot_spread))]
    if timing:
        cmd.append("--timing")
    done = subprocess.run(cmd, capture_output=True, text=True)
    errors = [l for l in done.stderr.splitlines() if l.strip() and not l.startswith("wall_seconds: ")]
    if done.returncode not in (0, 1) or not done.stdout.strip():
        raise ChipError(errors[0] if errors else "mica2-net exited with %d" % done.returncode)
    try:
        report = json.loads(done.stdout)
    except ValueError:
        raise ChipError("mica2-net printed no JSON report")
    report["exit_status"] = done.returncode
    report["errors"] = errors
    for line in done.stderr.splitlines():
        if line.startswith("wall_seconds: "):
            report["wall_seconds"] = float(line.split(": ", 1)[1])
    return report


# --- serial reports ------------------------------------------------------------------

def app_of(image):
    """apps/<App> for an image built under apps/<App>/build/ (build/mica2/main.exe,
    or a variant's build/<name>/mica2/main.exe), else None."""
    image = os.path.abspath(image)
    apps = os.path.join(paths.ROOT, "apps") + os.sep
    if not image.startswith(apps):
        return None
    rel = image[len(apps):].split(os.sep)
    if "build" not in rel[1:] or "mica2" not in rel:
        return None
    return os.path.join(paths.ROOT, "apps", *rel[:rel.index("build", 1)])


_classes = {}


def message_classes(app):
    """AM type -> mig class for every nx_struct of the application's headers
    whose AM type its enum declares (AM_<STRUCT NAME>)."""
    if app in _classes:
        return _classes[app]
    found = {}
    for header in sorted(glob.glob(os.path.join(app, "*.h"))):
        with open(header, errors="replace") as f:
            text = f.read()
        for struct in re.findall(r"\bnx_struct\s+(\w+)\s*\{", text):
            if not re.search(r"\bAM_%s\b" % struct.upper(), text):
                continue
            try:
                cls = messages.load(header, struct, include_dirs=[app])
            except messages.MessageError:
                continue
            am = getattr(cls, "get_amType", None)
            if am is not None and am() is not None:
                found[am()] = (struct, cls)
    _classes[app] = found
    return found


def serial_reports(image, capture):
    """The last record of each message kind a mote wrote to its serial port,
    {struct: fields}, decoded through the application's nx_structs; {} for
    an image that is not an application's build or a capture with none."""
    app = app_of(image)
    if not app or not os.path.exists(capture):
        return {}
    classes = message_classes(app)
    if not classes:
        return {}
    with open(capture, "rb") as f:
        records, _ = dump.decode_stream(f.read())
    last = {}
    for r in records:
        if r.get("am_type") in classes and "payload" in r:
            struct, cls = classes[r["am_type"]]
            try:
                fields = messages.decode(cls, bytes.fromhex(r["payload"]))
            except (messages.MessageError, ValueError):
                continue
            fields["count"] = last.get(struct, {}).get("count", 0) + 1
            last[struct] = fields
    return last


def simulate(motes, seconds, topology=None, loss=None, seed=1, serial_dir=None, boot_spread=None):
    """run() plus each mote's decoded serial reports (under "serial")."""
    with tempfile.TemporaryDirectory() as tmp:
        where = serial_dir or tmp
        report = run(motes, seconds, topology=topology, loss=loss, seed=seed, serial_dir=where,
                     boot_spread=boot_spread)
        for m in report["per_mote"]:
            m["serial"] = serial_reports(m["image"], os.path.join(where, "mote-%d.bin" % m["id"]))
    return report


# --- what `lightgrid chip` prints --------------------------------------------------

def _seconds(cycles):
    return cycles / CPU_HZ


def summary_lines(report):
    out = []
    links = report["topology"]
    out.append("chip simulation: %d mote%s, %g s simulated, seed %d, links: %s%s%s"
               % (report["motes"], "s" if report["motes"] != 1 else "", report["seconds"],
                  report["seed"], links if links != "all-to-all" else "every mote hears every other at -60 dBm",
                  ", loss %g" % report["loss"] if report["loss"] else "",
                  ", boots within %g s" % report["boot_spread"] if report.get("boot_spread") else ""))
    out.append("radio: %d frames sent, %d heard cleanly, missed %d to collisions, %d to loss, "
               "%d too weak, %d not listening"
               % (report["frames_sent"], report["frames_heard"], report["frames_missed_collision"],
                  report["frames_missed_loss"], report["frames_missed_weak"],
                  report["frames_missed_not_listening"]))
    for m in report["per_mote"]:
        out.append("")
        state = m["stop"]
        if state != "running":
            state += " at cycle %d (%.6f s), pc %s: %s" % (m["stop_cycle"], _seconds(m["stop_cycle"]),
                                                           m["stop_pc"], m["stop_reason"])
        booted = " (booted at %.6f s)" % _seconds(m["boot_cycle"]) if m.get("boot_cycle") else ""
        out.append("mote %d (%s)%s: %s" % (m["id"], m["image"], booted, state))
        out.append("  packets: sent %d frame%s (%d bad CRC, %d cut short), %d ack%s; heard %d cleanly; "
                   "missed %d to collisions, %d to loss, %d too weak, %d not listening"
                   % (m["frames_sent"], "" if m["frames_sent"] == 1 else "s", m["frames_sent_bad_crc"],
                      m["frames_truncated"], m["acks_sent"], "" if m["acks_sent"] == 1 else "s",
                      m["frames_heard"], m["frames_missed_collision"], m["frames_missed_loss"],
                      m["frames_missed_weak"], m["frames_missed_not_listening"]))
        cpu = ["%s %.3f s" % (mode.replace("_", " "), _seconds(m["cpu_%s_cycles" % mode]))
               for mode in CPU_MODES if m.get("cpu_%s_cycles" % mode)]
        out.append("  cpu: duty cycle %.2f %%; %s" % (100.0 * m["cpu_duty_cycle"], ", ".join(cpu)))
        radio = ["%s %.3f s" % (mode.replace("_", " "), _seconds(m["radio_%s_cycles" % mode]))
                 for mode in RADIO_MODES if m.get("radio_%s_cycles" % mode)]
        pa = ["PA_POW %s %.3f s" % (k[len("radio_tx_cycles_pa_pow_"):], _seconds(v))
              for k, v in sorted(m.items()) if k.startswith("radio_tx_cycles_pa_pow_")]
        out.append("  radio: %s%s" % (", ".join(radio) or "never on",
                                      " (TX at %s)" % ", ".join(pa) if pa else ""))
        out.append("  stack: %d bytes at most (RAM above the static data, which ends at 0x%04x)"
                   % (m["stack_max_bytes"], m["bss_end"]))
        for struct, fields in sorted(m.get("serial", {}).items()):
            shown = ", ".join("%s %s" % (k, v) for k, v in fields.items() if k != "count")
            out.append("  serial: %s (last of %d): %s" % (struct, fields["count"], shown))
    return out


# --- speed ---------------------------------------------------------------------------

RADIO_COUNTER = os.path.join(paths.ROOT, "apps", "tests", "RadioCounter")


def image_sizes(elf):
    """(ROM, RAM) bytes of an AVR image as TinyOS counts them: .text + .data, .data + .bss."""
    try:
        done = subprocess.run(["avr-size", "-A", elf], capture_output=True, text=True)
    except FileNotFoundError:
        raise ChipError("cannot run avr-size: binutils-avr not installed?")
    if done.returncode != 0:
        raise ChipError(done.stderr.strip() or "avr-size failed on %s" % elf)
    size = {}
    for line in done.stdout.splitlines():
        fields = line.split()
        if len(fields) >= 2 and fields[0].startswith(".") and fields[1].isdigit():
            size[fields[0]] = int(fields[1])
    return (size.get(".text", 0) + size.get(".data", 0), size.get(".data", 0) + size.get(".bss", 0))


def bench(seconds=20.0, cases=(2, 6, 20), out=print):
    """RadioCounter for mica2 (every mote broadcasts 4 frames a second and
    listens the rest of the time) on N chips booted within the first second:
    its ROM and RAM, simulated seconds per wall second (the harness's own
    clock, so process start-up is not counted), and per mote (the median
    over the motes) the CPU duty cycle, the time in each radio mode and the
    deepest stack."""
    _make(RADIO_COUNTER, "RadioCounter for mica2", goal="mica2")
    elf = os.path.join(RADIO_COUNTER, "build", "mica2", "main.exe")
    rom, ram = image_sizes(elf)
    out("radio_counter_mica2_rom_bytes: %d" % rom)
    out("radio_counter_mica2_ram_bytes: %d" % ram)
    for n in cases:
        r = run(["1-%d=%s" % (n, elf)], seconds, timing=True, boot_spread=1.0)
        motes = r["per_mote"]
        name = "chip_radio_counter_%d_motes" % n
        out("%s_sim_seconds: %g" % (name, seconds))
        out("%s_wall_seconds: %.3f" % (name, r["wall_seconds"]))
        out("%s_sim_to_wall: %.2f" % (name, seconds / r["wall_seconds"]))
        out("%s_frames_sent: %d" % (name, r["frames_sent"]))
        out("%s_frames_heard: %d" % (name, r["frames_heard"]))
        out("%s_cpu_duty_cycle: %.4f" % (name, statistics.median(m["cpu_duty_cycle"] for m in motes)))
        for mode in RADIO_MODES:
            share = statistics.median(m["radio_%s_cycles" % mode] / m["cycles"] for m in motes)
            out("%s_radio_%s_share: %.5f" % (name, mode, share))
        out("%s_stack_max_bytes: %d" % (name, max(m["stack_max_bytes"] for m in motes)))
    out("figures: RadioCounter (apps/tests/RadioCounter), motes booted within 1 s, %g s simulated; "
        "per-mote figures are medians over the motes" % seconds)
