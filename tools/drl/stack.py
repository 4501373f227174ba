"""The worst-case stack of an AVR image (an ATmega128 one: 16-bit PC, so a
call or an interrupt pushes 2 bytes), worked out statically from
`avr-objdump -d` and its symbol table.

Each function is followed instruction by instruction along its branches
(skips included), keeping the bytes it has pushed since its entry: push and
pop, `rcall .+0` (2 bytes, avr-gcc's way of reserving a small frame), and
the frame avr-gcc allocates by copying SP into a register pair
(`in r28,__SP_L__` / `in r29,__SP_H__`), moving the pair (`sbiw`, `adiw`,
`subi`/`sbci`) and writing it back (`out __SP_H__` / `out __SP_L__`); SP
loaded with constants (the start-up code's RAMEND) counts from the top of
RAM. A call adds its return address and the callee's depth at the height
it is made from; a jump out of the function (a tail call, or start-up code
falling through to the next symbol) adds the target's depth at the height
it leaves. gcc's switch tables (`jmp __tablejump2__`, or an `ijmp`) go to
the words of .progmem.gcc_sw_table (between the vectors and
__trampolines_start) that land in the function itself.

The image's bound is the deepest path from the reset vector plus the
interrupts: handlers run with interrupts off (avr-gcc `signal`) unless one
enables them (a `sei` anywhere it reaches), so the bound adds the deepest
single handler; if some handlers enable interrupts, it adds each of those
once (assuming none is re-entered while it runs) and the deepest of the
others. An indirect call (icall/eicall) or jump that is not a switch
table, recursion, SP set from a value the analysis cannot follow, a return
with bytes still pushed, or -mcall-prologues' __prologue_saves__ make the
bound unknown: the result names the function and why.

    python -m drl.stack IMAGE [--json]
    python -m drl.stack IMAGE --check NAME [--ram 4096]    (the Mica2 build's check)
    python -m drl.stack --bench      (static against measured on mica2-net, per image)
"""

import argparse
import json
import os
import re
import subprocess
import sys

RAM_BYTES = 4096          # ATmega128: 0x0100-0x10FF
RAMEND = 0x10FF
VECTORS = 35              # ATmega128 vectors, 4 bytes each (jmp)
RETURN_ADDRESS = 2        # bytes a call or an interrupt pushes (16-bit PC)
SP_L, SP_H = 0x3D, 0x3E   # I/O addresses; memory-mapped at +0x20
TABLEJUMPS = ("__tablejump2__", "__tablejump__", "__tablejump_elpm__")
CALL_SAVED = frozenset(list(range(2, 18)) + [28, 29])
BRANCHES = frozenset("breq brne brcs brcc brsh brlo brmi brpl brge brlt brhs brhc brts brtc "
                     "brvs brvc brie brid brbs brbc".split())
JUMPS = frozenset("jmp rjmp call rcall".split())
SKIPS = frozenset("cpse sbrc sbrs sbic sbis".split())
NO_WRITE = frozenset("cp cpc cpi cpse sbrc sbrs push tst bst out st std sts".split())
PAIR_WRITES = frozenset("movw adiw sbiw".split())
MULTIPLIES = frozenset("mul muls mulsu fmul fmuls fmulsu".split())
POINTERS = {"X": 26, "Y": 28, "Z": 30}
MAX_VISITS = 32           # revisits of one instruction before the stack is said to grow in a loop


class StackError(RuntimeError):
    """The image cannot be read (not an AVR ELF, objdump missing)."""


class Unknown(Exception):
    def __init__(self, function, why):
        Exception.__init__(self, "%s: %s" % (function, why))
        self.function, self.why = function, why


class Insn:
    __slots__ = ("addr", "size", "op", "args", "target")

    def __init__(self, addr, size, op, args, target):
        self.addr, self.size, self.op, self.args, self.target = addr, size, op, args, target


_LINE = re.compile(r"^\s*([0-9a-f]+):\t((?:[0-9a-f]{2} )+)\s*\t(\S+)\s*([^;]*)(?:;\s*(.*))?$")
_SYMBOL = re.compile(r"^([0-9a-f]{8}) (.{7}) (\S+)\t([0-9a-f]+) (?:\.hidden )?(\S+)$")
_SECTION = re.compile(r"^\s*\d+ (\S+)\s+([0-9a-f]+) ")
_HEX = re.compile(r"0x([0-9a-f]+)")
_REG = re.compile(r"r(\d+)$")


def read(elf, objdump="avr-objdump"):
    """(section sizes, symbols [(addr, flags, section, size, name)], instructions {addr: Insn},
    .text bytes {addr: byte})."""
    try:
        done = subprocess.run([objdump, "-h", "-t", "-d", "-z", elf], capture_output=True, text=True)
    except FileNotFoundError:
        raise StackError("cannot run %s: binutils-avr not installed?" % objdump)
    if done.returncode != 0:
        raise StackError((done.stderr.strip() or "%s failed" % objdump) + " (%s)" % elf)
    if "file format elf32-avr" not in done.stdout:
        raise StackError("%s is not an AVR ELF image" % elf)
    sections, symbols, insns, flash = {}, [], {}, {}
    part = None
    for line in done.stdout.splitlines():
        if line.startswith("Sections:"):
            part = "h"
        elif line.startswith("SYMBOL TABLE:"):
            part = "t"
        elif line.startswith("Disassembly of section"):
            part = "d" if line.rstrip().endswith(".text:") else None
        elif part == "h":
            m = _SECTION.match(line)
            if m:
                sections[m.group(1)] = int(m.group(2), 16)
        elif part == "t":
            m = _SYMBOL.match(line)
            if m:
                symbols.append((int(m.group(1), 16), m.group(2), m.group(3), int(m.group(4), 16), m.group(5)))
        elif part == "d":
            m = _LINE.match(line)
            if m:
                addr = int(m.group(1), 16)
                raw = m.group(2).split()
                size = len(raw)
                for i, b in enumerate(raw):
                    flash[addr + i] = int(b, 16)
                op = m.group(3)
                args = [a.strip() for a in m.group(4).split(",")] if m.group(4).strip() else []
                target = None
                if op in BRANCHES or op in ("rjmp", "rcall"):
                    t = _HEX.match(m.group(5) or "")
                    target = int(t.group(1), 16) if t else None
                elif op in ("jmp", "call") and args:
                    target = int(args[0], 0)
                insns[addr] = Insn(addr, size, op, args, target)
    return sections, symbols, insns, flash


def _reg(text):
    m = _REG.match(text)
    return int(m.group(1)) if m else None


def _imm(text):
    return int(text, 0) & 0xFF


def _writes(insn):
    """The registers an instruction changes (call clobbers aside)."""
    op, args = insn.op, insn.args
    out = set()
    if op in MULTIPLIES:
        out.update((0, 1))
    if op in ("lpm", "elpm") and not args:
        out.add(0)
    for a in args:
        bare = a.strip("+-")
        if bare in POINTERS and a != bare:          # X+, -Y, Z+: the pointer moves
            out.update((POINTERS[bare], POINTERS[bare] + 1))
    if args and op not in NO_WRITE:
        r = _reg(args[0])
        if r is not None:
            out.add(r)
            if op in PAIR_WRITES:
                out.add(r + 1)
    return out


class Result:
    """A function's worst depth (bytes below its entry SP, its own return
    address not counted) and the deepest path through it."""

    def __init__(self, depth, path, sei):
        self.depth, self.path, self.sei = depth, path, sei


class Image:
    def __init__(self, elf, objdump="avr-objdump", vectors=VECTORS, ramend=None):
        self.elf = elf
        self.sections, symbols, self.insns, self.flash = read(elf, objdump)
        self.addrs = sorted(self.insns)
        self.next = {a: b for a, b in zip(self.addrs, self.addrs[1:])}
        self.vectors = vectors
        text = [s for s in symbols if s[2] == ".text"]
        # Regions: functions (F), global and weak symbols (start-up code, libgcc)
        # and objects (data in flash); local labels are inside them.
        starts = {s[0] for s in text if "F" in s[1] or "O" in s[1] or s[1][0] in "gw" or s[1][1] == "w"}
        starts.add(0)
        self.starts = sorted(starts)
        self.names = {}
        for addr, flags, _, _, name in sorted(text, key=lambda s: ("F" not in s[1], s[1][0] not in "gw")):
            if not name.startswith(".") and addr not in self.names and "d" not in flags[5:6]:
                self.names[addr] = name
        self.named = {v: k for k, v in self.names.items()}
        self.tablejumps = {s[0] for s in text if s[4] in TABLEJUMPS}
        self.helpers = {s[0] for s in text if s[4] in ("__prologue_saves__", "__epilogue_restores__")}
        for s in symbols:
            if s[4] == "__stack" and ramend is None:
                ramend = s[0] & 0xFFFF
        self.ramend = RAMEND if ramend is None else ramend
        tramp = [s[0] for s in symbols if s[4] == "__trampolines_start"]
        self.table = []                     # switch-table targets (byte addresses)
        if tramp:
            a = 4 * vectors
            while a + 1 < tramp[0]:
                word = self._word(a)
                if word is not None and 2 * word in self.insns:
                    self.table.append(2 * word)
                a += 2
        self.memo = {}
        self.active = []

    def _word(self, addr):
        """The 16-bit word at a flash address, from the listing's raw bytes."""
        if addr not in self.flash or addr + 1 not in self.flash:
            return None
        return self.flash[addr] | self.flash[addr + 1] << 8

    def name(self, addr):
        if addr in self.names:
            return self.names[addr]
        start = self.region(addr)[0]
        return "%s+0x%x" % (self.names.get(start, "0x%x" % start), addr - start)

    def region(self, addr):
        lo, hi = 0, len(self.starts)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if self.starts[mid] <= addr:
                lo = mid
            else:
                hi = mid
        start = self.starts[lo]
        end = self.starts[lo + 1] if lo + 1 < len(self.starts) else (self.addrs[-1] + 4 if self.addrs else 0)
        return start, end

    # --- one function ----------------------------------------------------------------

    def depth(self, entry):
        if entry in self.memo:
            return self.memo[entry]
        if entry in self.active:
            cycle = self.active[self.active.index(entry):] + [entry]
            raise Unknown(self.name(entry), "recursion (%s)" % " > ".join(self.name(a) for a in cycle))
        self.active.append(entry)
        try:
            result = self._walk(entry)
        finally:
            self.active.pop()
        self.memo[entry] = result
        return result

    def _walk(self, entry):
        fname = self.name(entry)
        start, end = self.region(entry)
        if entry in self.helpers:
            raise Unknown(fname, "-mcall-prologues' register save helpers are not analysed")
        best = Result(0, [], False)
        sei = False
        seen = {}
        visits = {}
        work = [(entry, 0, {1: ("const", 0)}, None)]     # r1: avr-gcc's zero register

        def deeper(d, path):
            nonlocal best
            if d > best.depth:
                best = Result(d, path, False)

        def transfer(target, h, via):
            nonlocal sei
            if target not in self.insns:
                raise Unknown(fname, "jumps to 0x%x, outside the code" % target)
            r = self.depth(target)
            sei = sei or r.sei
            deeper(h + via + r.depth, [self.name(target)] + r.path)

        while work:
            addr, h, regs, sph = work.pop()
            if not start <= addr < end:
                transfer(addr, h, 0)            # falls through into the next symbol
                continue
            if addr in seen:
                old_h, old_regs, old_sph = seen[addr]
                merged = {r: v for r, v in regs.items() if old_regs.get(r) == v}
                msph = sph if sph == old_sph else None
                if h <= old_h and merged == old_regs and msph == old_sph:
                    continue
                visits[addr] = visits.get(addr, 0) + 1
                if visits[addr] > MAX_VISITS:
                    raise Unknown(fname, "the stack grows in a loop (at 0x%x)" % addr)
                h, regs, sph = max(h, old_h), merged, msph
            seen[addr] = (h, regs, sph)
            insn = self.insns.get(addr)
            if insn is None:
                raise Unknown(fname, "runs into 0x%x, which is not an instruction" % addr)
            op, args = insn.op, insn.args
            if op.startswith(".") or (insn.target is None and (op in BRANCHES or op in JUMPS)):
                raise Unknown(fname, "runs into %s at 0x%x, which the analysis cannot follow" % (op, addr))
            nxt = addr + insn.size
            regs = dict(regs)
            succ = [nxt]
            written = _writes(insn)

            if op == "push":
                h += 1
            elif op == "pop":
                h -= 1
                if h < 0:
                    raise Unknown(fname, "pops below its entry (0x%x)" % addr)
            elif op in ("call", "rcall"):
                if op == "rcall" and insn.target == nxt:
                    h += 2                       # rcall .+0: two bytes of frame
                else:
                    if insn.target in self.tablejumps:
                        raise Unknown(fname, "calls a switch-table helper (0x%x)" % addr)
                    transfer(insn.target, h, RETURN_ADDRESS)
                    written = set(range(32)) - CALL_SAVED - {1}
            elif op in ("jmp", "rjmp"):
                t = insn.target
                if t in self.tablejumps:
                    succ = self._cases(fname, start, end, addr)
                    written = {0, 30, 31}
                elif start <= t < end:
                    succ = [t]
                else:
                    transfer(t, h, 0)
                    succ = []
            elif op in ("ijmp", "eijmp"):
                succ = self._cases(fname, start, end, addr)
            elif op in ("icall", "eicall"):
                raise Unknown(fname, "indirect call (%s at 0x%x)" % (op, addr))
            elif op in ("ret", "reti"):
                if h != 0:
                    raise Unknown(fname, "returns with %d bytes still pushed (0x%x)" % (h, addr))
                succ = []
            elif op in BRANCHES:
                succ = [nxt, insn.target]
            elif op in SKIPS:
                succ = [nxt, self.next.get(nxt, nxt + 2)]
            elif op == "sei" or (op == "bset" and args == ["7"]):
                sei = True
            elif op in ("in", "lds"):
                port = int(args[1], 0) - (0x20 if op == "lds" else 0)
                if port in (SP_L, SP_H):
                    regs[_reg(args[0])] = ("lo" if port == SP_L else "hi", h)
                    written = set()
            elif op in ("out", "sts"):
                port = int(args[0], 0) - (0x20 if op == "sts" else 0)
                if port in (SP_L, SP_H):
                    v = regs.get(_reg(args[1]))
                    if port == SP_H:
                        sph = v if v else ("?",)
                    else:
                        h = self._sp(fname, addr, v, sph)
                        sph = None
            elif op == "ldi":
                regs[_reg(args[0])] = ("const", _imm(args[1]))
                written = set()
            elif op in ("sbiw", "adiw"):
                lo = _reg(args[0])
                k = int(args[1], 0) * (1 if op == "sbiw" else -1)
                if regs.get(lo, (None,))[0] == "lo" and regs.get(lo + 1) == ("hi", regs[lo][1]):
                    v = regs[lo][1] + k
                    regs[lo], regs[lo + 1] = ("lo", v), ("hi", v)
                    written = set()
            elif op in ("eor", "sub", "clr") and (op == "clr" or args[0] == args[1]):
                regs[_reg(args[0])] = ("const", 0)
                written = set()
            elif op in ("subi", "sub"):
                lo, k = _reg(args[0]), self._operand(op, args, regs)
                v = regs.get(lo)
                if v and v[0] == "lo" and k is not None:
                    regs[lo] = ("lo-", v[1], k)
                    written = set()
            elif op in ("sbci", "sbc"):
                hi, k = _reg(args[0]), self._operand(op, args, regs)
                v, w = regs.get(hi - 1), regs.get(hi)
                if v and v[0] == "lo-" and w == ("hi", v[1]) and k is not None:
                    k = (k << 8) | v[2]
                    k = k - 0x10000 if k >= 0x8000 else k
                    regs[hi - 1], regs[hi] = ("lo", v[1] + k), ("hi", v[1] + k)
                    written = set()
            elif op in ("movw", "mov"):
                d, s = _reg(args[0]), _reg(args[1])
                moved = {}
                for i in range(2 if op == "movw" else 1):
                    if s + i in regs:
                        moved[d + i] = regs[s + i]
                for r in written:
                    regs.pop(r, None)
                regs.update(moved)
                written = set()

            for r in written:
                regs.pop(r, None)
            for r, v in list(regs.items()):        # a subi not followed by its sbci
                if v[0] == "lo-" and op != "subi":
                    del regs[r]
            deeper(h, [])
            for s in succ:
                work.append((s, h, regs, sph))
        best.sei = sei
        return best

    @staticmethod
    def _operand(op, args, regs):
        """The constant an immediate or register operand holds, else None."""
        if op.endswith("i"):
            return _imm(args[1])
        v = regs.get(_reg(args[1]))
        return v[1] if v and v[0] == "const" else None

    def _cases(self, fname, start, end, addr):
        cases = [t for t in self.table if start <= t < end]
        if not cases:
            raise Unknown(fname, "indirect jump (0x%x) with no switch table in the function" % addr)
        return cases

    def _sp(self, fname, addr, lo, hi):
        """The height after SP_L is written from lo (SP_H from hi before)."""
        if lo and hi and lo[0] == "lo" and hi == ("hi", lo[1]):
            return lo[1]
        if lo and hi and lo[0] == "const" and hi[0] == "const":
            return self.ramend - ((hi[1] << 8) | lo[1])
        raise Unknown(fname, "sets SP to a value the analysis does not follow (0x%x)" % addr)

    # --- the image ---------------------------------------------------------------------

    def vector_targets(self):
        """[(vector number, target address)] of the jmp table at 0."""
        out = []
        for i in range(self.vectors):
            insn = self.insns.get(4 * i)
            if insn is None or insn.op not in ("jmp", "rjmp") or insn.target is None:
                break
            out.append((i, insn.target))
        return out

    def analyse(self):
        static = {s: self.sections.get(s, 0) for s in (".data", ".bss", ".noinit")}
        out = {"image": self.elf, "static_ram_bytes": sum(static.values()),
               "sections": static, "ram_bytes": RAM_BYTES}
        vecs = self.vector_targets()
        if not vecs:
            raise StackError("%s has no vector table at 0" % self.elf)
        bad = self.named.get("__bad_interrupt")
        try:
            reset = self.depth(vecs[0][1])
            handlers = []
            for number, target in vecs[1:]:
                if target == bad or target == 0:
                    continue
                r = self.depth(target)
                handlers.append({"vector": number, "name": self.name(target),
                                 "depth": RETURN_ADDRESS + r.depth, "path": [self.name(target)] + r.path,
                                 "enables_interrupts": r.sei})
        except Unknown as u:
            out.update(stack_bytes=None, unknown_function=u.function, unknown_reason=u.why,
                       total_bytes=None)
            return out
        nesting = [h for h in handlers if h["enables_interrupts"]]
        others = [h for h in handlers if not h["enables_interrupts"]]
        top = max(others, key=lambda h: h["depth"]) if others else None
        interrupts = sum(h["depth"] for h in nesting) + (top["depth"] if top else 0)
        ipath = [p for h in nesting + ([top] if top else []) for p in [" > ".join(h["path"])]]
        out.update(reset_bytes=reset.depth, reset_path=["reset"] + reset.path,
                   interrupt_bytes=interrupts, interrupt_paths=ipath, handlers=handlers,
                   nesting_handlers=[h["name"] for h in nesting],
                   stack_bytes=reset.depth + interrupts)
        out["total_bytes"] = out["static_ram_bytes"] + out["stack_bytes"]
        return out


def analyse(elf, objdump="avr-objdump"):
    """The report of one image (a dict; stack_bytes None when the bound is unknown)."""
    return Image(elf, objdump).analyse()


def deepest(report, functions=4):
    """The deepest path's top functions, as one short string."""
    reset = report["reset_path"]
    if "main" in reset:                   # the start-up code before it is no news
        reset = reset[reset.index("main"):]
    text = " > ".join(reset[:functions])
    if report["interrupt_paths"]:
        text += " + interrupt " + " + ".join(" > ".join(p.split(" > ")[:2]) for p in report["interrupt_paths"])
    return text


def lines(report):
    """The human-readable report."""
    s = report["sections"]
    out = ["image: %s" % report["image"],
           "static RAM: %d bytes (.data %d + .bss %d + .noinit %d)"
           % (report["static_ram_bytes"], s[".data"], s[".bss"], s[".noinit"])]
    if report["stack_bytes"] is None:
        out.append("stack: unknown: %s: %s" % (report["unknown_function"], report["unknown_reason"]))
        return out
    out.append("stack: %d bytes at most: %d from reset (%s) + %d for interrupts"
               % (report["stack_bytes"], report["reset_bytes"], " > ".join(report["reset_path"]),
                  report["interrupt_bytes"]))
    for h in sorted(report["handlers"], key=lambda h: -h["depth"]):
        out.append("  vector %d %s: %d bytes%s (%s)" % (h["vector"], h["name"], h["depth"],
                                                      ", enables interrupts" if h["enables_interrupts"] else "",
                                                      " > ".join(h["path"])))
    if report["nesting_handlers"]:
        out.append("  handlers that enable interrupts, each counted once (assumed not re-entered): %s"
                   % ", ".join(report["nesting_handlers"]))
    out.append("total: %d of %d bytes of RAM" % (report["total_bytes"], report["ram_bytes"]))
    return out


def check(report, name, ram=RAM_BYTES):
    """(exit status, stdout line, stderr line or None) of the build's check."""
    if report["stack_bytes"] is None:
        return 0, None, ("mica2: warning: %s: no static stack bound: %s: %s"
                         % (name, report["unknown_function"], report["unknown_reason"]))
    line = "%16d bytes of stack at most (static bound)" % report["stack_bytes"]
    if report["total_bytes"] > ram:
        return 1, line, ("mica2: %s: static RAM %d bytes + stack bound %d bytes = %d > %d bytes of RAM "
                         "(deepest: %s)" % (name, report["static_ram_bytes"], report["stack_bytes"],
                                            report["total_bytes"], ram, deepest(report)))
    return 0, line, None


# --- static against measured: the Mica2 images on mica2-net -------------------------

SIMPLE_IMAGES = (("blink", "Blink", 1, 3.0), ("serial_counter", "tests/SerialCounter", 1, 3.0),
                 ("radio_counter", "tests/RadioCounter", 2, 5.0))
TESTBED_LEARNERS = ("il", "cql")


def _build(app_dir, words=()):
    done = subprocess.run(["make", "-s", "mica2"] + list(words), cwd=app_dir, capture_output=True, text=True)
    for line in done.stdout.splitlines():
        if done.returncode == 0 and line.strip().startswith("compiled ") and " to " in line:
            return os.path.join(app_dir, line.split(" to ", 1)[1].strip())
    raise StackError("make mica2 %s in %s failed:\n%s" % (" ".join(words), app_dir, done.stderr.strip()))


def measure(iterations=6, learners=TESTBED_LEARNERS, simple=SIMPLE_IMAGES):
    """{image name: (static report, deepest stack measured on mica2-net)} for
    Blink, SerialCounter, RadioCounter (2 motes) and the light-grid testbed
    of each learner (room node and 5 motes, Setting 2, `iterations` periods):
    a short run of each, so the measured figure is what those runs reached."""
    from . import chip, paths, testbed
    out = {}
    for name, app, motes, seconds in simple:
        elf = _build(os.path.join(paths.ROOT, "apps", app))
        run = chip.run(["1-%d=%s" % (motes, elf)] if motes > 1 else ["1=%s" % elf], seconds,
                       boot_spread=0.5 if motes > 1 else None)
        out[name] = (analyse(elf), max(m["stack_max_bytes"] for m in run["per_mote"]))
    for learner in learners:
        room, mote = testbed.build_mica2(learner, 2, 100)
        seconds = 1.0 + testbed.period_ms(learner, 2, image=mote) / 1024.0 * (iterations + 4)
        run = testbed.run_chip(room, mote, 5, seconds)
        per = run["chip"]["per_mote"]
        out["room_node_%s" % learner] = (analyse(room), max(m["stack_max_bytes"] for m in per if m["id"] == 0))
        out["lightgrid_%s" % learner] = (analyse(mote), max(m["stack_max_bytes"] for m in per if m["id"] != 0))
    return out


def bench(out=print, **kw):
    """`stack_static_<image>: N` and `stack_measured_<image>: N` lines (bytes)."""
    for name, (report, measured) in measure(**kw).items():
        static = report["stack_bytes"]
        out("stack_static_%s: %s" % (name, "unknown" if static is None else static))
        out("stack_measured_%s: %d" % (name, measured))
        out("stack_static_ram_%s: %d" % (name, report["static_ram_bytes"]))
    out("figures: stack bytes, static bound (tools/drl/stack.py) and deepest measured on mica2-net "
        "(short runs: Blink, SerialCounter 3 s, RadioCounter 2 motes 5 s, testbed Setting 2 for 10 periods)")


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m drl.stack", description=__doc__.split("\n\n")[0])
    p.add_argument("image", nargs="?", help="an AVR ELF image (build/mica2/main.exe)")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--check", metavar="NAME",
                   help="the build's check: one line with the bound; exit 1 (naming NAME) when static RAM "
                        "plus the bound exceed --ram; a warning when the bound is unknown")
    p.add_argument("--ram", type=int, default=RAM_BYTES, help="bytes of RAM (default %d)" % RAM_BYTES)
    p.add_argument("--objdump", default="avr-objdump")
    p.add_argument("--bench", action="store_true",
                   help="build the Mica2 images, run them briefly on mica2-net, print static and measured stacks")
    a = p.parse_args(argv)
    if a.bench:
        bench()
        return 0
    if not a.image:
        p.error("give an image (or --bench)")
    try:
        report = analyse(a.image, a.objdump)
    except StackError as e:
        print("stack: error: %s" % e, file=sys.stderr)
        return 2
    report["ram_bytes"] = a.ram
    if a.check:
        status, line, err = check(report, a.check, a.ram)
        if line:
            print(line)
        if err:
            sys.stdout.flush()
            print(err, file=sys.stderr)
        return status
    if a.json:
        json.dump(report, sys.stdout, indent=1)
        print()
    else:
        print("\n".join(lines(report)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
