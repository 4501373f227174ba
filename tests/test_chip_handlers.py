"""mica2-net --handlers: a mote's active CPU cycles by handler -- each
interrupt vector (the SPI's split by the CC1000's mode), each task (a run of
SchedulerBasicP__runTask), and boot and loop for the rest -- so that a
packet simulator can charge each handler run what it costs on the chip.

The firmware: apps/Blink, apps/tests/SerialCounter and apps/tests/RadioCounter
for mica2, and a small C program that nests interrupts into its handler and
its tasks, built here. Runs are a few simulated seconds.
"""

import subprocess

import pytest

import mica2_helpers as m2
from drl import chip

CPU_HZ = 7372800
BYTE_CYCLES = 3072                  # one radio byte, one SPI interrupt: 2400 a second
# ATmega128 vectors (avr-libc's iom128.h)
TIMER2_COMP = 9
TIMER1_COMPA = 12
TIMER0_COMP = 15                    # TMilli's alarm (platforms/mica2/AlarmCounterMilliP.nc)
USART0_TX = 20
SYMBOL = "SchedulerBasicP__runTask"


@pytest.fixture(scope="module")
def images():
    chip.build()
    return {"blink": m2.build_mica2("Blink").elf,
            "serial": m2.build_mica2("tests/SerialCounter").elf,
            "radio": m2.build_mica2("tests/RadioCounter").elf}


def harness(*args):
    return m2.run([chip.HARNESS] + [str(a) for a in args])


def check_sum(m):
    """Every active cycle is one handler's, sleep none's."""
    h = m["handlers"]
    assert sum(v["cycles"] for v in h.values()) == m["cpu_active_cycles"]
    assert all(v["runs"] > 0 and v["cycles"] > 0 for v in h.values()), h


def tasks(h):
    return {int(k[len("task_"):]): v for k, v in h.items() if k.startswith("task_")}


def mean(v):
    return v["cycles"] / v["runs"]


def test_blink(images):
    r = chip.run(["1=%s" % images["blink"]], 5, handlers=[1])
    m = r["per_mote"][0]
    h = m["handlers"]
    check_sum(m)
    assert h["boot"]["runs"] == m["boots"] == 1
    # the keys: boot, loop, TMilli's compare and the tasks, nothing else
    assert set(h) == {"boot", "loop", "vector_%d" % TIMER0_COMP} | {"task_%d" % t for t in tasks(h)}
    # Timer0's compare: at each alarm (each 250 ms of LED0, which the 500 and
    # 1000 ms timers share) and at most MAXT = 230 ticks apart: twice a period
    alarm = h["vector_%d" % TIMER0_COMP]
    fires = m["led0_changes"]
    assert fires == 20
    assert fires <= alarm["runs"] <= 2 * fires + 2
    assert 50 <= mean(alarm) <= 1000
    # the timers fire in tasks: at least one run per alarm
    assert sum(v["runs"] for v in tasks(h).values()) >= fires
    # each wakeup is an interrupt's
    assert 0 < h["loop"]["runs"] <= alarm["runs"]


def test_text_lines_are_the_json(images):
    args = ["--mote", "1=%s" % images["blink"], "--seconds", "2", "--handlers", "1"]
    text = harness(*args)
    assert text.returncode == 0, text.stderr
    lines = m2.parse_motes(text.stdout)[1]
    r = chip.run(["1=%s" % images["blink"]], 2, handlers=[1])
    h = r["per_mote"][0]["handlers"]
    got = {k: int(v) for k, v in lines.items() if k.startswith("handler_")}
    assert got == {"handler_%s_%s" % (k, what): v[what] for k, v in h.items() for what in ("runs", "cycles")}
    # in order: boot, loop, the vectors, the tasks
    keys = [k for k in text.stdout.split("\n") if " handler_" in k and k.endswith(tuple("0123456789"))]
    names = [k.split(" handler_", 1)[1].rsplit("_", 1)[0] for k in keys[::2]]
    assert names[:2] == ["boot", "loop"] and names == list(h)


def test_serial_counter(images):
    r = chip.run(["1=%s" % images["serial"]], 5, handlers=[1])
    m = r["per_mote"][0]
    h = m["handlers"]
    check_sum(m)
    assert h["boot"]["runs"] == 1
    # one transmit-complete interrupt a byte
    assert m["uart_bytes"] > 500
    assert h["vector_%d" % USART0_TX]["runs"] == m["uart_bytes"]
    assert h["vector_%d" % TIMER0_COMP]["runs"] > 0
    assert len(tasks(h)) >= 3


def test_radio_counter_two_motes(images):
    seconds = 4
    r = chip.run(["1-2=%s" % images["radio"]], seconds, handlers=["1-2"])
    for m in r["per_mote"]:
        h = m["handlers"]
        check_sum(m)
        assert h["boot"]["runs"] == 1
        assert m["frames_sent"] > 0 and m["frames_heard"] > 0
        # one SPI interrupt per byte time the CC1000 listened, or sent
        rx_bytes = m["radio_rx_cycles"] / BYTE_CYCLES
        per_second = h["spi_rx"]["runs"] / (m["radio_rx_cycles"] / CPU_HZ)
        assert abs(per_second - 2400) < 0.01 * 2400
        assert abs(h["spi_rx"]["runs"] - rx_bytes) <= 0.01 * rx_bytes
        assert h["spi_tx"]["runs"] > 0
        assert abs(h["spi_tx"]["runs"] - m["radio_tx_cycles"] / BYTE_CYCLES) <= 0.05 * h["spi_tx"]["runs"]
        # a byte's handling fits in its byte time
        assert 30 <= mean(h["spi_rx"]) <= 768 and 30 <= mean(h["spi_tx"]) <= 768
        assert h["spi_rx"]["runs"] + h["spi_tx"]["runs"] > 0.9 * seconds * 2400
        assert tasks(h) and h["vector_%d" % TIMER0_COMP]["runs"] > 0


def test_handlers_do_not_change_the_simulation(images):
    args = ["--mote", "1-2=%s" % images["radio"], "--seconds", "2", "--boot-spread", "0.5"]
    plain = harness(*args)
    counted = harness(*args, "--handlers", "2")
    assert plain.returncode == counted.returncode == 0
    kept = [l for l in counted.stdout.splitlines() if not l.startswith("mote 2 handler_")]
    assert kept == plain.stdout.splitlines()
    assert len(counted.stdout.splitlines()) > len(kept)


def test_reboot_and_off_boot_again(images):
    r = chip.run(["1-2=%s" % images["radio"]], 3, handlers=["1-2"], reboot=[(1, 1.5)], off=[(2, 1.0, 2.0)])
    for m in r["per_mote"]:
        h = m["handlers"]
        check_sum(m)
        assert m["boots"] == 2 and h["boot"]["runs"] == 2
        assert h["loop"]["runs"] > 0
    one = chip.run(["1=%s" % images["radio"]], 1, handlers=[1])["per_mote"][0]["handlers"]["boot"]
    assert all(m["handlers"]["boot"]["cycles"] > 1.5 * one["cycles"] for m in r["per_mote"])


def test_with_profile(images):
    r = chip.run(["1=%s" % images["radio"]], 1, handlers=[1], profile={1: chip.DEFAULT_CLASSES})
    m = r["per_mote"][0]
    check_sum(m)
    assert sum(m["profile"]["totals"].values()) == m["cpu_active_cycles"]
    alone = chip.run(["1=%s" % images["radio"]], 1, handlers=[1])["per_mote"][0]
    assert alone["handlers"] == m["handlers"]


# --- nested interrupts and tasks, measured exactly -------------------------------------

NESTED_C = r"""
#include <avr/io.h>
#include <avr/interrupt.h>
#include <avr/sleep.h>
#include <stdint.h>

volatile uint8_t pending;
volatile uint16_t outer_runs, inner_runs, tasks_run;

/* the task runner, as SchedulerBasicP's: a local function, the id in r24 */
static __attribute__((noinline, noclone, used)) void SchedulerBasicP__runTask(uint8_t id)
{
	for (volatile uint16_t i = 0; i < 40 * (id + 1); i++)
		;
	tasks_run++;
}

/* every 20000 cycles: a fixed busy loop, open to interrupts */
ISR(TIMER1_COMPA_vect, ISR_NOBLOCK)
{
	for (volatile uint16_t i = 0; i < 150; i++)
		;
	outer_runs++;
	pending = 1;
}

#ifdef INNER
/* every 800 cycles: inside the outer handler, the tasks, the loop, sleep */
ISR(TIMER2_COMP_vect)
{
	inner_runs++;
}
#endif

int main(void)
{
	uint8_t n = 0;
	OCR1A = 19999;
	TCCR1B = (1 << WGM12) | (1 << CS10);		/* CTC, no prescaler */
	TIMSK |= 1 << OCIE1A;
#ifdef INNER
	OCR2 = 99;
	TCCR2 = (1 << WGM21) | (1 << CS21);		/* CTC, clk / 8 */
	TIMSK |= 1 << OCIE2;
#endif
	set_sleep_mode(SLEEP_MODE_IDLE);
	for (;;) {
		cli();
		while (!pending) {
			sleep_enable();
			sei();
			sleep_cpu();
			sleep_disable();
			cli();
		}
		pending = 0;
		sei();
		SchedulerBasicP__runTask(n++ & 3);
	}
}
"""


def test_nested_interrupts_count_to_the_inner_one(tmp_path):
    """An interruptible handler and four tasks of fixed work, with and without
    a fast interrupt nested into them: their cycles per run are the same
    either way (the nested interrupt's are its own), every task run and
    interrupt is counted, and all add up to the active cycles."""
    (tmp_path / "t.c").write_text(NESTED_C)
    got = {}
    for kind in ("PLAIN", "INNER"):
        elf = str(tmp_path / ("%s.elf" % kind))
        subprocess.run(["avr-gcc", "-mmcu=atmega128", "-Os", "-D" + kind, "-o", elf, str(tmp_path / "t.c")],
                       check=True)
        # the run ends while the mote sleeps, between two timer periods
        r = chip.run(["1=%s" % elf], 0.5013, handlers=[1], dump={1: ["outer_runs", "inner_runs", "tasks_run"]})
        m = r["per_mote"][0]
        assert m["stop"] == "running"
        check_sum(m)
        count = {s: int.from_bytes(b, "little") for s, b in m["dump"].items()}
        h = m["handlers"]
        outer = h["vector_%d" % TIMER1_COMPA]
        assert outer["runs"] == count["outer_runs"] == 184
        assert sum(v["runs"] for v in tasks(h).values()) == count["tasks_run"] == 184
        assert sorted(tasks(h)) == [0, 1, 2, 3]
        assert h["loop"]["runs"] >= outer["runs"]
        if kind == "INNER":
            assert h["vector_%d" % TIMER2_COMP]["runs"] == count["inner_runs"] > 4000
        else:
            assert "vector_%d" % TIMER2_COMP not in h
            assert h["loop"]["runs"] == outer["runs"]
        for v in [outer] + list(tasks(h).values()):
            assert v["cycles"] % v["runs"] == 0
        got[kind] = {k: mean(v) for k, v in h.items() if k != "loop" and k != "boot"}
    inner = got["INNER"].pop("vector_%d" % TIMER2_COMP)
    assert got["INNER"] == got["PLAIN"]
    assert 20 <= inner <= 60
    per_task = [got["PLAIN"]["task_%d" % t] for t in range(4)]
    steps = {b - a for a, b in zip(per_task, per_task[1:])}
    assert len(steps) == 1 and steps.pop() > 40 * 4          # 40 loops more per id


# --- bad input -------------------------------------------------------------------------

def test_image_without_the_scheduler_is_an_input_error(images):
    bare = chip.build_test_firmware()["rx"]
    done = harness("--mote", "1=%s" % images["blink"], "--mote", "2=%s" % bare, "--seconds", "0.1",
                   "--handlers", "1-2")
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("mica2-net: "), done.stderr
    assert bare in lines[0] and SYMBOL in lines[0]
    assert not done.stdout
    with pytest.raises(chip.ChipError, match=SYMBOL):
        chip.run(["1=%s" % bare], 0.1, handlers=[1])
    # the motes not named run as before
    assert chip.run(["1=%s" % bare], 0.1, handlers=[])["exit_status"] == 0


@pytest.mark.parametrize("value, named", [
    ("3", "--handlers 3: mote 3 has no --mote"),
    ("x", "'x' is not a node id"),
    ("2-1", "the range 2-1 is empty"),
])
def test_bad_handlers_value(images, value, named):
    done = harness("--mote", "1-2=%s" % images["blink"], "--seconds", "0.1", "--handlers", value)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], done.stderr
