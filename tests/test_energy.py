"""The per-mote energy ledger against the Mica2 currents of platform.md 2.1
(and 2.2 for the CC1000's start-up states), written out here on their own so
that a slip in platforms/mica2/Mica2Currents.h shows."""

import math
import re

import pytest
from TOSSIM import SimError, Tossim

V = 3.0
MA_RX, MA_TX, MA_LED, MA_CPU, MA_IDLE, MA_SAVE = 7.03, 8.47, 2.2, 8.0, 3.2, 0.110
MA_RADIO_DOWN, MA_CRYSTAL, MA_BIAS, MA_UART_TX = 0.0002, 0.06, 1.38, 0.055


def radio_joules(e, ma_tx=MA_TX):
    return (MA_RADIO_DOWN * e["radio_off_s"] + MA_CRYSTAL * e["radio_crystal_s"] + MA_BIAS * e["radio_bias_s"]
            + MA_RX * e["radio_rx_s"] + ma_tx * e["radio_tx_s"]) / 1000 * V


def test_radio_on_for_t_seconds_costs_current_times_3v_times_t(sim_app):
    t = Tossim([], app=sim_app("tests/TestEnergy"), motes=1)
    t.getNode(0).bootAtTime(123_456_789)
    t.runFor(30)
    e = t.getNode(0).energy()
    # TestEnergy keeps the radio listening for 10240 binary ms after start-up.
    assert e["radio_rx_s"] == pytest.approx(10.0, abs=2e-3)
    assert e["radio_tx_s"] == 0
    # Its one start: 2 ms with only the crystal running, 200 us with the bias
    # on too, as the CC1000 stack's start (platform.md 1.9).
    assert e["radio_crystal_s"] == pytest.approx(2e-3, abs=1e-9)
    assert e["radio_bias_s"] == pytest.approx(2e-4, abs=1e-9)
    # Powered down the rest of the 30 s after boot.
    powered = 30 - 123_456_789 / t.ticksPerSecond()
    assert e["radio_off_s"] + e["radio_crystal_s"] + e["radio_bias_s"] + e["radio_rx_s"] == pytest.approx(
        powered, rel=1e-9)
    assert e["radio_j"] == pytest.approx(radio_joules(e), rel=1e-12)


def charges(tmp_path, lines, name="charges.tsv"):
    path = tmp_path / name
    path.write_text("# simulator charge table 1\n" + "".join(l + "\n" for l in lines))
    return str(path)


def test_leds_and_cpu_are_charged(sim_app, tmp_path):
    t = Tossim([], app=sim_app("tests/TestEnergy"), motes=1)
    t.loadCharges(charges(tmp_path, ["unit boot 73728", "unit second_rx 368640"]))
    t.getNode(0).bootAtTime(0)
    t.runFor(30)
    e = t.getNode(0).energy()
    assert e["led0_s"] == pytest.approx(2.0, abs=2e-3)     # Led0 lit for 2048 binary ms
    assert e["led1_s"] == e["led2_s"] == 0
    assert e["led_j"] == pytest.approx(MA_LED / 1000 * V * e["led0_s"], rel=1e-12)
    # One boot at 10 ms of CPU, and 50 ms of CPU a second of listening.
    assert e["cpu_cycles"] == pytest.approx(73728 + 368640 * e["radio_rx_s"], rel=1e-12)
    assert e["cpu_active_s"] == pytest.approx(0.01 + 0.05 * e["radio_rx_s"], rel=1e-12)
    assert e["cpu_active_s"] + e["cpu_sleep_s"] == pytest.approx(30.0, rel=1e-12)
    # Asleep: IDLE while the radio listens (the CC1000 clocks bytes into the
    # SPI), POWER_SAVE otherwise; TestEnergy has no serial port on.
    assert e["cpu_idle_s"] + e["cpu_power_save_s"] == pytest.approx(e["cpu_sleep_s"], rel=1e-12)
    # (the active time is taken from the modes in proportion to their time)
    assert e["cpu_idle_s"] == pytest.approx((e["radio_rx_s"] + e["radio_tx_s"]) * e["cpu_sleep_s"] / 30, rel=2e-3)
    assert e["cpu_j"] == pytest.approx(
        (MA_CPU * e["cpu_active_s"] + MA_IDLE * e["cpu_idle_s"] + MA_SAVE * e["cpu_power_save_s"])
        / 1000 * V, rel=1e-12)
    assert e["total_j"] == pytest.approx(e["cpu_j"] + e["radio_j"] + e["led_j"], rel=1e-12)


def test_tasks_are_charged_by_id_and_unmeasured_ones_counted(sim_app, tmp_path):
    # Blink: a 250 ms timer, each fire one run of each of the timer's two
    # tasks (ids 0 and 1) and one alarm.
    t = Tossim([], app=sim_app("Blink"), motes=1)
    t.loadCharges(charges(tmp_path, ["task 0 1000", "task 1 -1"]))
    t.getNode(0).bootAtTime(0)
    t.runFor(10)
    e = t.getNode(0).energy()
    fires = e["cpu_cycles"] / 1000
    assert fires == int(fires) and 39 <= fires <= 41
    assert fires <= e["uncharged_runs"] <= fires + 1   # (the timer's first start runs task 1 too)
    t = Tossim([], app=sim_app("Blink"), motes=1)
    t.loadCharges(charges(tmp_path, ["unit alarm 500"], "alarm.tsv"))
    t.getNode(0).bootAtTime(0)
    t.runFor(10)
    assert t.getNode(0).energy()["cpu_cycles"] == 500 * fires


def test_without_charges_the_cpu_is_unknown(sim_app, tmp_path):
    t = Tossim([], app=sim_app("Blink"), motes=1)
    t.getNode(0).bootAtTime(0)
    t.runFor(2)
    e = t.getNode(0).energy()
    assert math.isnan(e["cpu_active_s"]) and math.isnan(e["cpu_j"]) and math.isnan(e["total_j"])
    assert e["led_j"] > 0


@pytest.mark.parametrize("lines, message", [
    (["unit warp 5"], "no such unit: 'unit warp 5'"),
    (["task 300 5"], "no such task id"),
    (["unit alarm"], "not 'unit NAME CYCLES'"),
    (["unit alarm -1"], "a unit's cycles are measured"),
])
def test_a_bad_charge_table_is_refused_naming_the_line(sim_app, tmp_path, lines, message):
    t = Tossim([], app=sim_app("Blink"), motes=1)
    with pytest.raises(SimError, match="line 2: " + re.escape(message)):
        t.loadCharges(charges(tmp_path, lines))
    (tmp_path / "plain.txt").write_text("unit alarm 5\n")
    with pytest.raises(SimError, match="not a charge table"):
        t.loadCharges(str(tmp_path / "plain.txt"))


def two_radio_counters(sim_dir, seconds):
    """Mote 0's energy after two RadioCounter motes ran on the ideal channel, and the simulation."""
    t = Tossim([], app=sim_dir, motes=2)
    t.radio().add(0, 1, -50)
    t.radio().setIdeal(True)
    for m in range(2):
        t.getNode(m).bootAtTime(1000 * (m + 1))
    t.runFor(seconds)
    return t.getNode(0).energy(), t


def test_transmitting_is_charged_at_the_tx_current(sim_app):
    e, t = two_radio_counters(sim_app("tests/RadioCounter"), 20)
    sent = t.getNode(0).radioStats()["tx_packets"]
    airtime = t.radio().airtime(7 + 2) / t.ticksPerSecond()
    assert e["radio_tx_s"] == pytest.approx(sent * airtime, rel=1e-9)
    assert e["radio_tx_ma"] == MA_TX          # the default preset's PA_POW, 0x0F
    assert e["radio_j"] == pytest.approx(radio_joules(e), rel=1e-12)
    # the radio is on from start-up (2.2 ms after boot) to the end
    assert e["radio_rx_s"] + e["radio_tx_s"] == pytest.approx(20 - 2.2e-3 - 1e-7, abs=1e-6)


def test_a_uart_switched_on_keeps_the_cpu_in_idle(sim_app, tmp_path):
    # SerialCounter starts its serial port at boot and never stops it: the
    # Mica2 then idles between events (Mica2SleepRule.h), as on the chip.
    t = Tossim([], app=sim_app("tests/SerialCounter"), motes=1)
    t.loadCharges(charges(tmp_path, ["unit uart_tx_byte 300"]))
    t.getNode(0).bootAtTime(0)
    t.runFor(10)
    e = t.getNode(0).energy()
    assert e["cpu_idle_s"] == pytest.approx(e["cpu_sleep_s"], rel=1e-12)
    assert e["cpu_power_save_s"] == 0
    # The UART shifts each byte out in 10 bits at 57,600 baud, at its own current.
    sent = len(t.getNode(0).serialOutput())
    assert sent > 0 and e["uart_tx_s"] == pytest.approx(sent * 10 / 57600, rel=1e-6)   # whole ticks
    assert e["cpu_j"] == pytest.approx(
        (MA_CPU * e["cpu_active_s"] + MA_IDLE * e["cpu_idle_s"] + MA_UART_TX * e["uart_tx_s"]) / 1000 * V,
        rel=1e-12)
    # Blink never switches the UART on: power-save.
    t = Tossim([], app=sim_app("Blink"), motes=1)
    t.loadCharges(charges(tmp_path, ["unit alarm 300"]))
    t.getNode(0).bootAtTime(0)
    t.runFor(10)
    e = t.getNode(0).energy()
    assert e["cpu_power_save_s"] == pytest.approx(e["cpu_sleep_s"], rel=1e-12) and e["cpu_idle_s"] == 0


def test_an_unbooted_mote_uses_nothing(sim_app):
    t = Tossim([], app=sim_app("tests/TestEnergy"), motes=2)
    t.getNode(0).bootAtTime(0)
    t.runFor(5)
    assert t.getNode(1).energy()["total_j"] == 0


def test_a_build_at_another_rf_power_is_charged_at_its_tx_current(tmp_path):
    # CC1K_DEF_RFPOWER=0xFF: full power, 21.48 mA (PowerTOSSIM measured).
    from drl import energy, simrun
    e, _ = two_radio_counters(simrun.build("tests/RadioCounter", energy.FULL_POWER), 5)
    assert e["radio_tx_s"] > 0 and e["radio_tx_ma"] == 21.48
    assert e["radio_j"] == pytest.approx(radio_joules(e, ma_tx=21.48), rel=1e-12)
