"""What the learner's checkpoints cost (`scripts/lightgrid bench checkpoint`).

- Per learner, on the six-mote testbed on the chip network (mica2-net,
  Setting 2) with a checkpoint every 100 iterations for 350 iterations: the
  bytes a checkpoint takes in EEPROM (header and body, read back from a
  mote's EEPROM), the bytes the third save programmed (over the first, 200
  iterations older) and the time that took, the CPU cycles per save of
  tos/lib/checkpoint and the EEPROM driver, and the image's RAM against
  CHECKPOINT=0 (ROM and RAM).
- In the simulator, a whole 60,000-iteration run at the default period of
  500 iterations: the bytes programmed per mote, the most times any one
  cell was programmed, and how many such runs the EEPROM's 100,000 writes
  per cell last."""

from . import checkpoint, chip, experiment, simrun, testbed

CHIP_EVERY = 100
CHIP_ITERATIONS = 350
RUN_ITERATIONS = 60000
ENDURANCE = 100000          # writes per EEPROM cell (ATmega128 datasheet)


def chip_costs(learner, setting=2):
    room, mote = testbed.build_mica2(learner, setting, CHIP_ITERATIONS, checkpoint=CHIP_EVERY)
    period = testbed.period_ms(learner, setting, image=mote)
    seconds = 1.0 + period / 1024.0 * (CHIP_ITERATIONS + 4)
    run = testbed.run_chip(room, mote, 5, seconds, profile={1: chip.DEFAULT_CLASSES}, eeprom_out=[1])
    m = next(m for m in run["chip"]["per_mote"] if m["id"] == 1)
    final = run["motes"][1]["final"]
    saves = final["checkpoints"]
    cycles = m["profile"]["totals"]["checkpoint"]
    last = checkpoint.latest(m["eeprom"])
    _, off_mote = testbed.build_mica2(learner, setting, CHIP_ITERATIONS, checkpoint=0)
    return {
        "bytes": checkpoint.HEADER.size + last["length"],
        "saves": saves,
        "programmed_last_save": final["checkpoint_programmed"],
        "program_ms_last_save": final["checkpoint_programmed"] * m["eeprom_busy_cycles"]
        / max(m["eeprom_bytes_programmed"], 1) / chip.CPU_HZ * 1000,
        "cycles_per_save": cycles / max(saves, 1),
        "rom_ram": chip.image_sizes(mote),
        "rom_ram_without": chip.image_sizes(off_mote),
    }


def run_wear(learner, setting=2, seed=1):
    sim_dir = experiment.build(learner, str(setting))
    res = simrun.batch(sim_dir, setting=experiment.setting_file(str(setting)), seed=seed,
                       iterations=RUN_ITERATIONS, per_mote=True)
    motes = [f for k, f in simrun.per_mote(res).items() if k != 0]
    most = max(int(f["eeprom_cell_max"]) for f in motes)
    return {
        "programmed_per_mote": sum(int(f["eeprom_programmed"]) for f in motes) / len(motes),
        "cell_max": most,
        "runs_endured": ENDURANCE // max(most, 1),
    }


def bench(learners=testbed.LEARNERS, out=print):
    for learner in learners:
        c = chip_costs(learner)
        w = run_wear(learner)
        p = "checkpoint_%s_" % learner
        out(p + "bytes: %d" % c["bytes"])
        out(p + "programmed_bytes_per_save: %d" % c["programmed_last_save"])
        out(p + "program_ms_per_save: %.0f" % c["program_ms_last_save"])
        out(p + "cycles_per_save: %.0f" % c["cycles_per_save"])
        out(p + "rom_bytes: %d (without: %d)" % (c["rom_ram"][0], c["rom_ram_without"][0]))
        out(p + "ram_bytes: %d (without: %d)" % (c["rom_ram"][1], c["rom_ram_without"][1]))
        out(p + "programmed_bytes_per_run: %.0f" % w["programmed_per_mote"])
        out(p + "writes_per_cell_per_run: %d" % w["cell_max"])
        out(p + "runs_the_eeprom_lasts: %d" % w["runs_endured"])
    out("figures: per learner, Setting 2; bytes, programmed bytes, time and cycles per save on mica2-net "
        "(room node + 5 motes, a checkpoint every %d iterations for %d iterations: the third save, over "
        "the first; cycles of tos/lib/checkpoint and the EEPROM driver, mote 1); programmed bytes and "
        "writes per cell over a %d-iteration run in the simulator at the default 500 iterations per "
        "checkpoint (the most of the five motes); the EEPROM lasts %d writes per cell"
        % (CHIP_EVERY, CHIP_ITERATIONS, RUN_ITERATIONS, ENDURANCE))
