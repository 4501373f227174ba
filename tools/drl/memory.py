"""RAM a learner takes, read from the symbol table of its simulator build.

Under -fnesc-simulate every module variable is an array over the motes the
build was made for, so a variable's size on one mote is its symbol's size
divided by that count. The learners' tables are arrays of int16, uint16 and
uint8, which have the same size on the AVR; the rest of a learner's state
(message buffers, bookkeeping) may differ by a few bytes of alignment."""

import os
import re
import subprocess

# The components of lib/drl and the variables that are learnt tables.
LEARNER_COMPONENTS = ("QTableC", "QLearnerP", "ExchangeP", "GlobalRewardP", "NeighbourRewardP",
                      "LocalRewardC", "TrafficC", "EpsilonGreedyP", "BoltzmannP", "FMQP", "WoLFP",
                      "OptDRLP", "DVFP", "CQLP", "CentralP")
TABLE_VARIABLES = ("q", "visits", "policy", "maxR", "n", "nmax", "pi", "avg", "visitsOfState",
                   "unary", "pair")
SYMBOL = re.compile(r"^(%s)(?:__\d+)?__(\w+)$" % "|".join(LEARNER_COMPONENTS))


def sim_max_motes(sim_dir):
    with open(os.path.join(sim_dir, "flags")) as f:
        m = re.search(r"-fnesc-nido-tosnodes=(\d+)", f.read())
    return int(m.group(1))


def data_symbols(binary):
    """Sizes in bytes of the data and bss symbols of a binary, by name."""
    out = subprocess.run(["nm", "-S", binary], capture_output=True, text=True, check=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in "bBdD":
            sizes[parts[3]] = int(parts[1], 16)
    return sizes


def learner_ram(sim_dir):
    """{"tables": bytes, "total": bytes} per mote for the learner of this build."""
    motes = sim_max_motes(sim_dir)
    tables = total = 0
    for name, whole in data_symbols(os.path.join(sim_dir, "simapp")).items():
        m = SYMBOL.match(name)
        if not m:
            continue
        size = whole // motes
        total += size
        if m.group(2) in TABLE_VARIABLES:
            tables += size
    return {"tables": tables, "total": total}
