"""The Mica2's energy, as the simulated chip spends it.

mica2-net reports, per mote, the cycles spent active and in each sleep mode
the firmware chose (MCUCR's SM bits at each `sleep`), the time the CC1000
spent in each of its modes (and in TX by PA_POW byte), the cycles UART0
spent shifting bytes out, and the cycles each LED was lit. This module
prices them with the currents of platforms/mica2/Mica2Currents.h, the table
the packet simulator's ledger prices with too, so that the two ledgers can
be compared (`scripts/lightgrid bench energy`)."""

import os
import re

from . import chip, paths

CURRENTS_H = os.path.join(paths.ROOT, "platforms", "mica2", "Mica2Currents.h")


def _read_currents(path=CURRENTS_H):
    """({NAME: value} of its #defines, {PA_POW: mA} of its TX table)."""
    with open(path) as f:
        text = f.read()
    defines = {m.group(1): float(m.group(2))
               for m in re.finditer(r"^#define MICA2_(?:MA_)?(\w+) ([0-9.]+)$", text, re.M)}
    table = text[text.index("MICA2_TX_MA_TABLE(X)"):]
    tx = {int(pa, 16): float(ma) for pa, ma in re.findall(r"X\((0x[0-9A-Fa-f]{2}), ([0-9.]+)\)", table)}
    return defines, tx


_MA, TX_MA = _read_currents()
VOLTAGE = _MA["VOLTAGE"]
# mA by ATmega128 state, named as the chip report names them.
CPU_MA = {"active": _MA["CPU_ACTIVE"], "idle": _MA["CPU_IDLE"], "adc_noise_reduction": _MA["CPU_ADC_NR"],
          "power_down": _MA["CPU_POWER_DOWN"], "power_save": _MA["CPU_POWER_SAVE"],
          "standby": _MA["CPU_STANDBY"], "extended_standby": _MA["CPU_EXT_STANDBY"]}
UART_TX_MA = _MA["UART_TX"]
EEPROM_WRITE_MA = _MA["EEPROM_WRITE"]
# mA by CC1000 state other than TX.
RADIO_MA = {"power_down": _MA["RADIO_POWER_DOWN"], "crystal": _MA["RADIO_CRYSTAL"], "bias": _MA["RADIO_BIAS"],
            "rx": _MA["RADIO_RX"]}
LED_MA = _MA["LED"]


class EnergyError(RuntimeError):
    pass


def tx_ma(pa_pow):
    """TX current at a PA_POW byte: the table's, or linear between its neighbours."""
    if pa_pow in TX_MA:
        return TX_MA[pa_pow]
    below = max(k for k in TX_MA if k < pa_pow)
    above = min(k for k in TX_MA if k > pa_pow)
    return TX_MA[below] + (TX_MA[above] - TX_MA[below]) * (pa_pow - below) / (above - below)


def _joules(ma, cycles):
    return ma / 1000.0 * VOLTAGE * cycles / chip.CPU_HZ


def chip_ledger(mote):
    """{"cpu", "radio", "leds", "total"} joules, and the seconds by CPU state,
    of one mote of a mica2-net report."""
    seconds, cpu = {}, 0.0
    for state, ma in CPU_MA.items():
        key = "cpu_%s_cycles" % state
        cycles = mote.get(key, 0)
        if state != "active" and key not in mote and state not in ("standby", "extended_standby"):
            raise EnergyError("the chip report has no %s" % key)
        seconds[state] = cycles / chip.CPU_HZ
        cpu += _joules(ma, cycles)
    cpu += _joules(UART_TX_MA, mote["uart_tx_cycles"])
    cpu += _joules(EEPROM_WRITE_MA, mote["eeprom_busy_cycles"])
    radio = sum(_joules(ma, mote["radio_%s_cycles" % state]) for state, ma in RADIO_MA.items())
    tx = 0
    for key, cycles in mote.items():
        if key.startswith("radio_tx_cycles_pa_pow_0x"):
            radio += _joules(tx_ma(int(key[-2:], 16)), cycles)
            tx += cycles
    if tx != mote["radio_tx_cycles"]:
        raise EnergyError("TX time by PA_POW (%d cycles) is not the TX time (%d)" % (tx, mote["radio_tx_cycles"]))
    leds = sum(_joules(LED_MA, mote["led%d_lit_cycles" % i]) for i in range(3))
    return {"cpu": cpu, "radio": radio, "leds": leds, "total": cpu + radio + leds, "cpu_seconds": seconds,
            "cpu_active_cycles": mote["cpu_active_cycles"]}


COMPONENTS = ("cpu", "radio", "leds")


def sim_ledger(fields):
    """The same split from a mote of simapp's per_mote (NaN where it is
    unknown, null in simapp's JSON)."""
    def known(key):
        return float("nan") if fields[key] is None else float(fields[key])
    return {"cpu": known("cpu_j"), "radio": known("radio_j"), "leds": known("led_j"),
            "total": known("energy_j"), "cpu_active_cycles": known("cpu_cycles")}


def _mean(ledgers):
    return {k: sum(l[k] for l in ledgers) / len(ledgers) for k in COMPONENTS + ("total", "cpu_active_cycles")}


def _app_pair(app, motes, seconds, variables=None):
    """One test application on both targets, built with the same make
    variables, all motes booted at 0: the per-mote mean of each ledger."""
    import os
    from . import handlers, simrun
    sim_dir = simrun.build(app, variables)
    image_dir = simrun.handler_table(app, variables)
    charges = handlers.charge_file(image_dir, sim_dir)
    res = simrun.batch(sim_dir, motes=motes, seconds=seconds, boot_spread=0, per_mote=True, charges=charges)
    sims = [sim_ledger(fields) for fields in simrun.per_mote(res).values()]
    elf = os.path.join(image_dir, "main.exe")
    report = chip.run(["0-%d=%s" % (motes - 1, elf)] if motes > 1 else ["0=%s" % elf], seconds)
    chips = [chip_ledger(m) for m in report["per_mote"]]
    return _mean(sims), _mean(chips)


# RadioCounter transmitting at full power (PA_POW 0xFF, 21.5 mA against the
# preset's 8.5), built beside the default build.
FULL_POWER = {"BUILDDIR": "build/pa-pow-ff", "CFLAGS": "-DCC1K_DEF_RFPOWER=0xFF"}


def _lightgrid_pair(learner, iterations, seeds=(1,)):
    """LightGrid on Setting 2 on both targets, the per-mote mean of each
    ledger over the five motes and the seeds. A learner that talks on the
    radio loses different messages on the two (the packet radio's collisions
    are not the chip's, frame for frame), learns differently and lights
    different levels in any one run; over seeds the LEDs compare (CQL: 0.76
    for seed 1 alone, 1.03 over seeds 1-10)."""
    import concurrent.futures
    from . import experiment, handlers, simrun, testbed
    sim_dir = testbed.build_sim(learner, 2, iterations)
    room_image, mote_image = testbed.build_mica2(learner, 2, iterations)
    charges = handlers.charge_file(simrun.handler_table(experiment.APP, {"DRL": learner, "SETTING": "2"}), sim_dir)
    seconds = 1.0 + testbed.period_ms(learner, 2, image=mote_image) / 1024.0 * (iterations + 4)

    def sides(seed):
        sim = testbed.run_sim(sim_dir, 5, seconds, seed=seed, channel="radio", charges=charges)
        sims = [sim_ledger(fields) for mote, fields in simrun.per_mote(sim["sim"]).items() if mote != 0]
        run = testbed.run_chip(room_image, mote_image, 5, seconds, seed=seed)
        chips = [chip_ledger(m) for m in run["chip"]["per_mote"] if m["id"] != 0]
        return sims, chips
    # The chip runs are single-threaded processes: two at a time on two cores.
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        runs = list(pool.map(sides, seeds))
    return _mean([l for s, _ in runs for l in s]), _mean([l for _, c in runs for l in c])


# CQL's LED energy compares only over seeds (see _lightgrid_pair).
CQL_SEEDS = tuple(range(1, 11))

CASES = (("blink", lambda: _app_pair("Blink", 1, 10.0)),
         ("serialcounter", lambda: _app_pair("tests/SerialCounter", 1, 10.0)),
         ("radiocounter", lambda: _app_pair("tests/RadioCounter", 2, 10.0)),
         ("radiocounter_pa_pow_ff", lambda: _app_pair("tests/RadioCounter", 2, 10.0, FULL_POWER)),
         ("lightgrid_il", lambda: _lightgrid_pair("il", 100)),
         ("lightgrid_cql", lambda: _lightgrid_pair("cql", 100, seeds=CQL_SEEDS)))


def bench(out=print):
    """energy_<app>_<component>_ratio: packet simulator / chip network, with
    each side's joules per mote on lines of their own."""
    for name, case in CASES:
        sim, real = case()
        for c in COMPONENTS + ("total",):
            out("energy_%s_%s_sim_joules: %.6f" % (name, c, sim[c]))
            out("energy_%s_%s_chip_joules: %.6f" % (name, c, real[c]))
            # A ratio of two nothings (Blink's radio, off: the chip's CC1000 draws
            # 0.2 uA powered down, the simulator counts 0) says nothing.
            meaningful = real[c] > 1e-4 or sim[c] > 1e-4
            out("energy_%s_%s_ratio: %s" % (name, c, "%.3f" % (sim[c] / real[c]) if meaningful and real[c] else "nan"))
        out("energy_%s_cpu_active_cycles_sim: %.0f" % (name, sim["cpu_active_cycles"]))
        out("energy_%s_cpu_active_cycles_chip: %.0f" % (name, real["cpu_active_cycles"]))
        out("energy_%s_cpu_active_ratio: %.3f" % (name, sim["cpu_active_cycles"] / real["cpu_active_cycles"]))
    out("figures: joules per mote (the mean over the motes; LightGrid: the five motes, not the room node), "
        "packet simulator (its packet radio) against the simulated chip for the same firmware and time; Blink and "
        "SerialCounter 10 s on one mote, RadioCounter 10 s on two (also at PA_POW 0xFF), LightGrid 100 iterations of "
        "Setting 2 (CQL: the mean of seeds 1-10); "
        "the simulator charges CPU cycles per handler run from each image's handler table (make mica2 handlers: "
        "Blink and SerialCounter 5 s, RadioCounter 5 s on two motes, LightGrid 30 iterations)")
    # What LightGrid's LED figures rest on: the messages each target delivered.
    from . import radiocmp
    radiocmp.bench(out)
