"""The packet simulator's energy ledger against the simulated chip's, for
the same firmware and time (tools/drl/energy.py prices the chip's cycles
by sleep mode, radio modes and LED time with the same currents)."""

import os

import pytest

from drl import chip, energy, simrun

MODES = ("idle", "adc_noise_reduction", "power_down", "power_save", "standby", "extended_standby")


def mode_seconds(app, seconds=10.0):
    """(simulator, chip) seconds asleep by mode of one mote booted at 0."""
    import TOSSIM
    t = TOSSIM.Tossim([], app=simrun.build(app), motes=1)
    t.getNode(0).bootAtTime(0)
    t.runFor(seconds)
    e = t.getNode(0).energy()
    d = simrun.app_dir(app)
    chip._make(d, app + " for mica2", goal="mica2")
    m = chip.run(["0=%s" % os.path.join(d, "build", "mica2", "main.exe")], seconds)["per_mote"][0]
    return ({mode: e["cpu_%s_s" % mode] for mode in MODES},
            {mode: m.get("cpu_%s_cycles" % mode, 0) / chip.CPU_HZ for mode in MODES})


@pytest.mark.parametrize("app,mode", [("Blink", "power_save"), ("tests/SerialCounter", "idle")])
def test_uart_off_sleeps_in_power_save_and_on_in_idle_on_both(app, mode):
    sim, real = mode_seconds(app)
    assert real[mode] > 9.8 and sim[mode] > 9.8            # nearly all of the 10 s
    for m in MODES:
        if m != mode:
            assert sim[m] == real[m] == 0, m
    assert sim[mode] == pytest.approx(real[mode], rel=0.01)


# RadioCounter's CPU is left out: its radio interrupts the MCU once per byte
# (2,400 times a second, ~145 cycles each), CPU time the simulator does not
# charge yet (per-handler cycles, issue 10): 0.89 of the chip's today.
@pytest.mark.parametrize("case,components", [("blink", energy.COMPONENTS),
                                             ("serialcounter", energy.COMPONENTS),
                                             ("radiocounter", ("radio", "leds"))])
def test_each_component_within_ten_percent_of_the_chip(case, components):
    sim, real = dict(energy.CASES)[case]()
    for c in components:
        if real[c] < 1e-4 and sim[c] < 1e-4:
            continue                                       # (Blink's radio: off on both)
        assert sim[c] == pytest.approx(real[c], rel=0.10), (case, c, sim[c], real[c])
