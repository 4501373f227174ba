"""What authentication costs (`scripts/lightgrid bench auth`).

- The MAC candidates on the ATmega128 (tests/c/avr/mac_bench.c): cycles per
  tag of a 16-byte header block and a 24-byte payload, and code bytes.
- Per learner, on the six-mote testbed on the chip network (mica2-net):
  the authentication layer's cycles per mote and iteration, and image sizes
  and stack bounds with AUTH=1 against AUTH=0; every frame is 8 bytes longer.
- The energy of an iteration, per mote, in the packet simulator charged
  with each image's handler table."""

import os
import subprocess

from . import chip, experiment, paths, testbed

MAC_BENCH = os.path.join(paths.ROOT, "tests", "c", "avr", "mac_bench.c")
CHASKEY = os.path.join(paths.ROOT, "lib", "auth", "chaskey.c")
CANDIDATES = ("CHASKEY", "XTEA", "SIPHASH")
REPS = 100                              # tags per run (mac_bench.c's REPS)
# The functions each candidate's code is made of (mac_bench.c inlines
# XTEA's and SipHash's tag into main, so their main less the empty build's).
CODE = {"CHASKEY": ("permute", "times_two", "absorb", "finish", "auth_chaskey_init", "auth_chaskey_tag"),
        "XTEA": ("encipher",), "SIPHASH": ()}


def _mac_build(candidate, out_dir):
    elf = os.path.join(out_dir, "mac_%s.elf" % candidate.lower())
    cmd = ["avr-gcc", "-mmcu=atmega128", "-Os", "-std=gnu99", "-I", os.path.dirname(CHASKEY),
           "-DMAC_%s" % candidate, "-o", elf, MAC_BENCH, CHASKEY]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise chip.ChipError("building %s failed: %s" % (elf, done.stderr.strip()))
    return elf


def _cycles(elf):
    chip.build()
    out = subprocess.run([os.path.join(chip.HARNESS_DIR, "build", "mica2-run"), elf],
                         capture_output=True, text=True).stdout
    return int([l for l in out.splitlines() if l.startswith("cycles:")][0].split()[1])


def _sizes(elf):
    out = subprocess.run(["avr-nm", "-S", elf], capture_output=True, text=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4:
            sizes[parts[3]] = int(parts[1], 16)
    return sizes


def mac_candidates():
    """{candidate: (cycles per tag, code bytes)}."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        empty = _mac_build("NONE", tmp)
        base_cycles, base_main = _cycles(empty), _sizes(empty)["main"]
        out = {}
        for c in CANDIDATES:
            elf = _mac_build(c, tmp)
            sizes = _sizes(elf)
            code = sum(sizes[f] for f in CODE[c]) + sizes["main"] - base_main
            out[c.lower()] = ((_cycles(elf) - base_cycles) / REPS, code)
    return out


def testbed_costs(learner, setting=2, iterations=60):
    """The learner's testbed with and without authentication."""
    on = testbed.measure(learner, setting, iterations)
    off_room, off_mote = testbed.build_mica2(learner, setting, iterations, auth=False)
    rom, ram = chip.image_sizes(off_mote)
    return on, {"rom_bytes": rom, "ram_bytes": ram, "stack_static_bytes": testbed._stack_bound(off_mote)}


def energy_per_iteration(learner, setting=2, iterations=2000):
    """Joules per mote and iteration, (with, without) authentication, on the
    ideal channel with each image's charges."""
    out = []
    for auth in (True, False):
        p = experiment.params(learner, setting, iterations=iterations, energy=True, auth=auth)
        r = experiment.run(p)
        out.append(r["energy_joules"]["total"] / len(r["motes"]) / iterations)
    return tuple(out)


def bench(learners=("dvf", "cql"), out=print):
    for name, (cycles, code) in mac_candidates().items():
        out("auth_mac_%s_cycles: %.0f" % (name, cycles))
        out("auth_mac_%s_code_bytes: %d" % (name, code))
    for learner in learners:
        on, off = testbed_costs(learner)
        out("auth_%s_rom_bytes: %d (without: %d)" % (learner, on["rom_bytes"], off["rom_bytes"]))
        out("auth_%s_ram_bytes: %d (without: %d)" % (learner, on["ram_bytes"], off["ram_bytes"]))
        out("auth_%s_stack_static_bytes: %d (without: %d)" % (learner, on["stack_static_bytes"],
                                                               off["stack_static_bytes"]))
        out("auth_%s_cycles_per_iteration_median: %.0f" % (learner, on["auth_cycles_median"]))
        with_j, without_j = energy_per_iteration(learner)
        out("auth_%s_energy_per_iteration_mj: %.4f (without: %.4f)" % (learner, 1e3 * with_j, 1e3 * without_j))
    out("auth_bytes_per_message: 8 (a 32-bit counter and a 32-bit tag)")
    out("figures: MAC cycles per tag of 40 bytes (16-byte header block + 24-byte payload) on the ATmega128 "
        "(mica2-run), code bytes of its functions; per learner, Setting 2, the testbed on mica2-net (60 "
        "iterations; the auth class of the profile: tos/lib/auth and lib/auth), and the packet simulator's "
        "energy per mote and iteration over 2,000 iterations, ideal channel, charged per handler")
