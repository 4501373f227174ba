"""Virtual timers on the Mica2 itself (mica2-run), where time runs on while
a handler works: a timer started by a handler that outlasted its tick
still waits its whole period (tos/system/VirtualizeTimerC.nc)."""

from mica2_helpers import build_harness, build_mica2, run_firmware

CPU_HZ = 7372800
TICK = CPU_HZ / 1024.0


def test_a_timer_started_from_a_long_handler_waits_its_period():
    build_harness()
    elf = build_mica2("tests/TestTimerStart").elf
    r = run_firmware(elf, CPU_HZ)          # one second
    first = [c for c, lit in r.led_changes(0) if lit]
    second = [c for c, lit in r.led_changes(1) if lit]
    assert first and second, r.leds
    # Led1 lights 100 binary ms after the second timer was started, 3 ms
    # into the first one's handler (before the fix: at once, 3 ms in).
    waited = (second[0] - first[0]) / TICK
    assert 100 <= waited <= 106, waited
