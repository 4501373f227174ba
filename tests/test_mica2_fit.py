"""Every learner that fits a Mica2 fits it with room to spare: static RAM
(.data + .bss) at most 3,072 bytes on every setting, as the build itself
checks, so that the ATmega128's last kilobyte stays for the stack; and the
Mica2 build's refusals and install checks."""

import concurrent.futures
import os
import re

import pytest

from conftest import ROOT
from mica2_helpers import run_make
from drl import learners

# Builds every learner's Mica2 image on every setting.
pytestmark = pytest.mark.slow

LIGHTGRID = os.path.join(ROOT, "apps", "LightGrid")
ROOM_NODE = os.path.join(ROOT, "apps", "RoomNode")
LEARNERS = learners.on_mica2()
SETTINGS = ["1", "2", "3", "4"]
LIMIT = 3072


def make(directory, *words):
    return run_make(["-s"] + list(words), cwd=directory)


def ram_of(done):
    m = re.search(r"(\d+) bytes in RAM", done.stdout)
    assert done.returncode == 0 and m, done.stderr
    return int(m.group(1))


def test_every_learner_and_the_room_node_fit_on_every_setting():
    cases = [(LIGHTGRID, "mica2", "DRL=%s" % l, "SETTING=%s" % s) for l in LEARNERS for s in SETTINGS]
    cases += [(ROOM_NODE, "mica2", "DRL=il", "SETTING=%s" % s) for s in SETTINGS]
    # Different learners and settings build in different directories.
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        rams = list(pool.map(lambda c: ram_of(make(*c)), cases))
    over = [(c[2:], ram) for c, ram in zip(cases, rams) if ram > LIMIT]
    assert over == []
    assert max(rams) > 1000                      # the figures are the images', not zeros


def test_an_image_over_the_limit_fails_and_is_not_left_installable():
    done = make(LIGHTGRID, "mica2", "DRL=il", "SETTING=2", "MICA2_RAM_LIMIT=600")
    assert done.returncode != 0
    assert re.search(r"mica2: \d+ bytes of static RAM \(\.data \d+ \+ \.bss \d+\) are over this "
                     r"application's limit of 600", done.stderr), done.stderr
    exe = os.path.join(LIGHTGRID, "build", "il-setting2-node", "mica2", "main.exe")
    assert not os.path.exists(exe) and os.path.exists(exe + ".too-big")
    assert ram_of(make(LIGHTGRID, "mica2", "DRL=il", "SETTING=2")) <= LIMIT
    assert os.path.exists(exe)


@pytest.mark.parametrize("directory,words,message", [
    (LIGHTGRID, ["DRL=central"], r"DRL=central does not fit a Mica2: .* = 177147 bytes for the 5 motes"),
    (LIGHTGRID, ["DRL=nope"], r"DRL=nope is not a learner"),
    (LIGHTGRID, ["SETTING=9"], r"SETTING=9: there is no setting file"),
    (LIGHTGRID, ["SETTING=%s" % os.path.join(ROOT, "lib", "games", "climbing.game")],
     r"is a matrix game: games are played by the simulator's built-in room only"),
    (LIGHTGRID, ["install,0", "mib510,/dev/null"], r"node 0 is not a mote of setting2.conf: its motes are nodes 1..5"),
    (LIGHTGRID, ["install.6", "mib510,/dev/null"], r"node 6 is not a mote of setting2.conf"),
    (ROOM_NODE, ["install,2", "mib510,/dev/null"], r"the room node is node 0 .* not install,2"),
    (ROOM_NODE, ["install.2", "mib510,/dev/null"], r"the room node is node 0 .* not install.2"),
    (ROOM_NODE, ["ENVIRONMENT=stormy"], r"ENVIRONMENT=stormy is not one of deterministic, partial, full"),
    (ROOM_NODE, ["RHO=1.5"], r"RHO=1.5 is not a probability"),
    (ROOM_NODE, ["SEED=-3"], r"SEED=-3 is not a seed"),
    (ROOM_NODE, ["ITERATIONS=0"], r"ITERATIONS=0 is not an iteration count"),
])
def test_bad_builds_and_installs_are_refused_before_building(directory, words, message):
    done = make(directory, "mica2", *words)
    assert done.returncode != 0
    assert re.search(message, done.stderr), done.stderr
    assert "compiling" not in done.stdout


@pytest.mark.parametrize("word", ["install,3", "install.3"])
def test_both_install_forms_set_the_node_id(word):
    done = make(LIGHTGRID, "-n", "mica2", word, "mib510,/dev/ttyUSB0")
    assert done.returncode == 0, done.stderr
    assert "TOS_NODE_ID?=3" in done.stdout and "-P/dev/ttyUSB0" in done.stdout
