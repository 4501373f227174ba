#!/usr/bin/env python3
"""Writes lib/drl/ExpTable.h, the e^-x lookup table behind Boltzmann sampling.

    python3 lib/drl/gen_exp_table.py            # rewrite ExpTable.h next to this file
    python3 lib/drl/gen_exp_table.py -o FILE    # write somewhere else (the tests do)
    python3 lib/drl/gen_exp_table.py --decay S  # print the decay constants for e^-S per step

The output depends on nothing but the constants below, so running it again
gives the same bytes; the header is committed so that builds need no Python.
"""
import argparse
import math
import os
import sys

SIZE = 256   # entries; with STEP_SHIFT = 4 the table covers x in [0, 16)
STEP_SHIFT = 4  # x advances by 2^-STEP_SHIFT = 1/16 per entry
ONE = 65535  # weight of x = 0, so the greedy action's weight fits in a uint16_t
PER_LINE = 8


def table():
    # Python's round() sends ties to even; write the rounding out so that the
    # rule is the one stated in the header (no entry is a tie in practice).
    return [int(math.floor(ONE * math.exp(-i / 2.0 ** STEP_SHIFT) + 0.5)) for i in range(SIZE)]


def header():
    rows = []
    t = table()
    for i in range(0, SIZE, PER_LINE):
        rows.append("  " + ", ".join("%6s" % ("%du" % w) for w in t[i:i + PER_LINE]) + ",")
    first_zero = next(i for i, w in enumerate(t) if w == 0)
    return """\
/* GENERATED FILE, do not edit: written by lib/drl/gen_exp_table.py
 * (python3 lib/drl/gen_exp_table.py rewrites it).
 *
 * DRL_EXP_NEG[i] = round(%(one)d * exp(-i / %(step)d)), i = 0 .. %(last)d: the weight
 * of an action whose value is i/%(step)d temperatures below the best one. Entry 0
 * is %(one)d, so the greedy action's weight is never 0; entries from %(zero)d on
 * round to 0 and are kept only so that the index range is a plain power of two.
 * On the AVR the table lives in flash (PROGMEM, %(bytes)d bytes) and is read with
 * pgm_read_word; on the host it is an ordinary const array.
 */
#ifndef DRL_EXP_TABLE_H
#define DRL_EXP_TABLE_H

#include <stdint.h>
#ifdef __AVR__
#include <avr/pgmspace.h>
#define DRL_EXP_NEG_STORAGE PROGMEM
#else
#define DRL_EXP_NEG_STORAGE
#endif

#define DRL_EXP_NEG_SIZE %(size)d
#define DRL_EXP_NEG_STEP_SHIFT %(shift)d /* index = x * 2^%(shift)d */

static const uint16_t DRL_EXP_NEG[DRL_EXP_NEG_SIZE] DRL_EXP_NEG_STORAGE = {
%(rows)s
};

/* i must be below DRL_EXP_NEG_SIZE. */
static inline uint16_t drl_exp_neg(uint16_t i)
{
#ifdef __AVR__
  return pgm_read_word(&DRL_EXP_NEG[i]);
#else
  return DRL_EXP_NEG[i];
#endif
}

#endif
""" % dict(one=ONE, step=2 ** STEP_SHIFT, last=SIZE - 1, zero=first_zero, bytes=2 * SIZE,
           size=SIZE, shift=STEP_SHIFT, rows="\n".join(rows))


def decay_constants(s):
    """d16 and d32 for a per-step factor e^-s (see Schedule.h)."""
    f = math.exp(-s)
    return int(math.floor(65536 * f + 0.5)), int(math.floor(4294967296 * f + 0.5))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                           "ExpTable.h"))
    ap.add_argument("--decay", type=float, metavar="S",
                    help="print d16 and d32 for a decay of e^-S per step instead of writing the table")
    args = ap.parse_args(argv)
    if args.decay is not None:
        if not args.decay > 0:
            ap.error("--decay needs S > 0")
        d16, d32 = decay_constants(args.decay)
        if d32 > 0xFFFFFFFF:
            ap.error("S is too small for a Q0.32 factor")
        print("d16 %d\nd32 %d" % (d16, d32))
        return 0
    text = header()
    # newline="\n" keeps the bytes the same on every host.
    with open(args.output, "w", newline="\n") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
