"""The static stack bound (tools/drl/stack.py): exact on a hand-written
image whose frames and call chain are known, unknown (and said why) for
recursion and indirect calls, never below what mica2-net measures on the
Mica2 images, and the build's refusal of an image whose static RAM and
stack bound exceed the ATmega128's 4096 bytes."""

import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT
from mica2_helpers import run_make
from drl import stack

BLINK = os.path.join(ROOT, "apps", "Blink")

# main: 2 pushes + a 10-byte frame (sbiw) = 12, rcall .+0 = 14, then calls
# small (2 pushes, a call of leaf, then a tail jump to tailee: 8 pushes) and
# big (2 pushes + a 300-byte frame (subi/sbci) + a push on one branch only +
# a call of leaf = 305). From reset: call main (2) + 12 + call big (2) + 305 = 321.
# Handlers: __vector_15 4 pushes + a call of leaf = 6, +2 = 8; __vector_16 5
# pushes, sei, a switch table whose second case pushes and calls leaf = 8,
# +2 = 10; __vector_17 3 pushes, +2 = 5. __vector_16 enables interrupts: the
# bound adds it (10) and the deepest of the others (8): 321 + 18 = 339.
HAND_MADE = r"""
	.text
	.global main
	.type main, @function
main:
	push r28
	push r29
	in r28, 0x3d
	in r29, 0x3e
	sbiw r28, 10
	in r0, 0x3f
	cli
	out 0x3e, r29
	out 0x3f, r0
	out 0x3d, r28
	sei
1:	rcall .+0
	pop r0
	pop r0
	call small
	sbrc r24, 0
	rjmp 2f
	call big
2:	rjmp 1b
	.size main, .-main

	.global leaf
	.type leaf, @function
leaf:
	ret
	.size leaf, .-leaf

	.global small
	.type small, @function
small:
	push r16
	push r17
	call leaf
	pop r17
	pop r16
	jmp tailee
	.size small, .-small

	.global tailee
	.type tailee, @function
tailee:
	push r2
	push r3
	push r4
	push r5
	push r6
	push r7
	push r8
	push r9
	pop r9
	pop r8
	pop r7
	pop r6
	pop r5
	pop r4
	pop r3
	pop r2
	ret
	.size tailee, .-tailee

	.global big
	.type big, @function
big:
	push r28
	push r29
	in r28, 0x3d
	in r29, 0x3e
	subi r28, lo8(300)
	sbci r29, hi8(300)
	in r0, 0x3f
	cli
	out 0x3e, r29
	out 0x3f, r0
	out 0x3d, r28
	tst r24
	breq 3f
	push r24
	call leaf
	pop r24
3:	subi r28, lo8(-300)
	sbci r29, hi8(-300)
	in r0, 0x3f
	cli
	out 0x3e, r29
	out 0x3f, r0
	out 0x3d, r28
	pop r29
	pop r28
	ret
	.size big, .-big

	.global __vector_15
	.type __vector_15, @function
__vector_15:
	push r1
	push r0
	in r0, 0x3f
	push r0
	eor r1, r1
	push r24
	call leaf
	pop r24
	pop r0
	out 0x3f, r0
	pop r0
	pop r1
	reti
	.size __vector_15, .-__vector_15

	.global __vector_16
	.type __vector_16, @function
__vector_16:
	push r1
	push r0
	in r0, 0x3f
	push r0
	push r30
	push r31
	sei
	ldi r30, pm_lo8(table)
	ldi r31, pm_hi8(table)
	add r30, r24
	adc r31, r1
	jmp __tablejump2__
case0:
	rjmp 4f
case1:
	push r24
	call leaf
	pop r24
4:	pop r31
	pop r30
	pop r0
	out 0x3f, r0
	pop r0
	pop r1
	reti
	.size __vector_16, .-__vector_16

	.global __vector_17
	.type __vector_17, @function
__vector_17:
	push r24
	push r25
	push r26
	pop r26
	pop r25
	pop r24
	reti
	.size __vector_17, .-__vector_17

	.section .progmem.gcc_sw_table, "a", @progbits
table:
	.word gs(case0)
	.word gs(case1)
"""

SWITCH = r"""
volatile unsigned char sink;
__attribute__((noinline)) void deep(void) {
  volatile unsigned char buf[200];
  buf[0] = sink; buf[199] = sink; sink = buf[0] + buf[199];
}
__attribute__((noinline)) void pick(unsigned char k) {
  switch (k) {
  case 0: sink = 3; break; case 1: sink = 5; break; case 2: sink = 9; break; case 3: deep(); break;
  case 4: sink = 17; break; case 5: sink = 33; break; case 6: sink = 65; break; case 7: sink = 2; break;
  case 8: sink = 4; break; case 9: sink = 8; break;
  }
}
int main(void) { for (;;) pick(sink); }
"""

RECURSION = r"""
volatile unsigned char sink;
__attribute__((noinline)) int down(int n) { return n ? down(n - 1) + sink : 0; }
int main(void) { for (;;) sink = down(sink); }
"""

INDIRECT = r"""
volatile unsigned char sink;
static void leaf(void) { sink = 1; }
void (*volatile hook)(void) = leaf;
int main(void) { for (;;) hook(); }
"""


def compile_avr(tmp_path, name, source):
    src = tmp_path / name
    src.write_text(source)
    elf = str(tmp_path / (name + ".elf"))
    done = subprocess.run(["avr-gcc", "-mmcu=atmega128", "-Os", "-o", elf, str(src)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return elf


def stack_cli(*args):
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "tools"))
    return subprocess.run([sys.executable, "-m", "drl.stack"] + list(args), capture_output=True, text=True,
                          env=env)


@pytest.fixture(scope="module")
def hand_made(tmp_path_factory):
    return compile_avr(tmp_path_factory.mktemp("stack"), "hand.S", HAND_MADE)


def test_the_bound_of_a_hand_made_image_is_exact(hand_made):
    image = stack.Image(hand_made)
    r = image.analyse()
    depth = {name: image.depth(image.named[name]).depth for name in ("leaf", "small", "tailee", "big", "main")}
    assert depth == {"leaf": 0, "small": 8, "tailee": 8, "big": 305, "main": 319}
    assert r["reset_bytes"] == 321 and r["reset_path"] == ["reset", "main", "big", "leaf"]
    assert {h["name"]: h["depth"] for h in r["handlers"]} == {"__vector_15": 8, "__vector_16": 10,
                                                              "__vector_17": 5}
    assert r["nesting_handlers"] == ["__vector_16"]
    assert r["interrupt_bytes"] == 18 and r["stack_bytes"] == 339
    assert r["static_ram_bytes"] == 0 and r["total_bytes"] == 339


def test_the_cases_of_a_switch_table_are_followed(tmp_path):
    image = stack.Image(compile_avr(tmp_path, "switch.c", SWITCH))
    assert image.table                                   # gcc made a jump table of it
    r = image.analyse()
    assert image.depth(image.named["deep"]).depth == 202     # push r28, r29 and the 200-byte array
    assert r["reset_path"][-2:] == ["pick", "deep"]
    assert r["stack_bytes"] >= 2 + 2 + 202


@pytest.mark.parametrize("source,function,why", [
    (RECURSION, "down", r"recursion \(down > down\)"),
    (INDIRECT, "main", r"indirect call \(icall at 0x[0-9a-f]+\)"),
])
def test_recursion_and_indirect_calls_leave_the_bound_unknown(tmp_path, source, function, why):
    elf = compile_avr(tmp_path, "unknown.c", source)
    r = stack.analyse(elf)
    assert r["stack_bytes"] is None and r["unknown_function"] == function
    assert re.fullmatch(why, r["unknown_reason"]), r["unknown_reason"]
    done = stack_cli("--check", "Probe", elf)                # the build warns, and goes on
    assert done.returncode == 0 and done.stdout == ""
    assert re.fullmatch(r"mica2: warning: Probe: no static stack bound: %s: %s\n" % (function, why), done.stderr)


def test_the_check_fails_over_the_ram_and_names_the_path(hand_made):
    done = stack_cli("--check", "Hand", "--ram", "338", hand_made)
    assert done.returncode == 1
    assert done.stdout.split() == ["339", "bytes", "of", "stack", "at", "most", "(static", "bound)"]
    assert done.stderr == ("mica2: Hand: static RAM 0 bytes + stack bound 339 bytes = 339 > 338 bytes of RAM "
                           "(deepest: main > big > leaf + interrupt __vector_16 > leaf + __vector_15 > leaf)\n")
    assert stack_cli("--check", "Hand", "--ram", "339", hand_made).returncode == 0
    done = stack_cli(hand_made)
    assert done.returncode == 0 and "stack: 339 bytes at most" in done.stdout


BALLAST = "unsigned char stack_test_ballast[STACK_TEST_BALLAST] __attribute__((used));\n"


def test_an_image_whose_ram_and_stack_exceed_4096_bytes_fails_to_build(tmp_path):
    """Blink with a static array (an extra C file sized by CFLAGS): one byte
    under the limit builds, one byte over fails with the check's line."""
    src = tmp_path / "ballast.c"
    src.write_text(BALLAST)

    def build(n):
        return run_make(["-s", "mica2", "BUILDDIR=%s" % (tmp_path / ("b%d" % n)),
                         "MICA2_C_SOURCES=%s" % src, "CFLAGS=-DSTACK_TEST_BALLAST=%d" % n], cwd=BLINK)
    small = build(1)
    assert small.returncode == 0, small.stderr
    ram = int(re.search(r"^\s*(\d+) bytes in RAM$", small.stdout, re.M).group(1))
    bound = int(re.search(r"^\s*(\d+) bytes of stack at most \(static bound\)$", small.stdout, re.M).group(1))
    assert 0 < bound < 1000
    fits = 4096 - bound - (ram - 1)                      # static RAM + bound = 4096 exactly
    assert build(fits).returncode == 0
    over = build(fits + 1)
    assert over.returncode != 0
    assert re.search(r"^mica2: BlinkAppC \(.*/b%d/mica2/main\.exe\): static RAM %d bytes \+ stack bound %d "
                     r"bytes = 4097 > 4096 bytes of RAM \(deepest: main > .*\)$" % (fits + 1, 4097 - bound, bound),
                     over.stderr, re.M), over.stderr
    exe = tmp_path / ("b%d" % (fits + 1)) / "mica2" / "main.exe"
    assert not exe.exists() and os.path.exists(str(exe) + ".too-big")
    assert not (exe.parent / "main.srec").exists()


def test_the_measured_stack_never_exceeds_the_static_bound():
    """Blink, SerialCounter, RadioCounter and the light-grid testbed (IL and
    CQL, room node and motes) briefly on mica2-net (about 10 s in all)."""
    figures = stack.measure(iterations=6)
    assert set(figures) == {"blink", "serial_counter", "radio_counter", "room_node_il", "lightgrid_il",
                            "room_node_cql", "lightgrid_cql"}
    for name, (report, measured) in figures.items():
        assert report["stack_bytes"] is not None, (name, report.get("unknown_reason"))
        assert 0 < measured <= report["stack_bytes"], (name, measured, report["stack_bytes"])
        assert report["total_bytes"] <= 4096
