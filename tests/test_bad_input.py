"""Bad input gets one clear error line and a non-zero exit."""

import os

import pytest
from TOSSIM import SimError, Tossim
from conftest import ROOT, one_error_line, radio_counter_simapp, run


simapp = radio_counter_simapp


def test_nonexistent_mote_id(sim_app):
    t = Tossim([], app=sim_app("tests/RadioCounter"), motes=10)
    with pytest.raises(SimError, match="no mote 10"):
        t.getNode(10)
    with pytest.raises(SimError, match="no mote"):
        t.radio().add(0, 10, -50)
    one_error_line(run([simapp(sim_app), "--motes", "5000"]), "--motes", "5000")


def test_negative_loss_probability(sim_app):
    t = Tossim([], app=sim_app("tests/RadioCounter"), motes=2)
    t.radio().add(0, 1, -50)
    with pytest.raises(SimError, match=r"-0.1 outside \[0, 1\]"):
        t.radio().setLoss(0, 1, -0.1)
    one_error_line(run([simapp(sim_app), "--loss", "-0.1"]), "--loss", "-0.1")


@pytest.mark.parametrize("text, words", [
    ("gain 0 1 -50\nlink 0 1 -50\n", [":2:", "unknown keyword 'link'"]),
    ("gain 0 7 -50\n", [":1:", "'7'", "not a mote"]),
    ("gain 0 1 loud\n", [":1:", "'loud' is not a number"]),
    ("gain 0 1\n", [":1:", "SRC DST VALUE"]),
    ("gain 0 1 -50\nloss 0 1 1.5\n", [":2:", "loss 1.5 outside [0, 1]"]),
])
def test_malformed_topology_file(sim_app, tmp_path, text, words):
    topo = tmp_path / "topo.txt"
    topo.write_text(text)
    done = run([simapp(sim_app), "--motes", "3", "--topology", str(topo)])
    line = one_error_line(done, str(topo), *words)
    t = Tossim([], app=sim_app("tests/RadioCounter"), motes=3)
    with pytest.raises(SimError) as err:
        t.radio().loadTopology(str(topo))
    assert str(err.value) in line


def test_missing_topology_file(sim_app, tmp_path):
    one_error_line(run([simapp(sim_app), "--topology", str(tmp_path / "none.txt")]), "none.txt")


def test_unknown_simapp_option(sim_app):
    one_error_line(run([simapp(sim_app), "--speed", "9"]), "unknown option '--speed'")
    one_error_line(run([simapp(sim_app), "--channel", "perfect"]), "'perfect'")


def test_unknown_make_target():
    done = run(["make", "-s", "frobnicate"], cwd=ROOT)
    one_error_line(done, "frobnicate")
    done = run(["make", "-s", "frobnicate"], cwd=os.path.join(ROOT, "apps", "tests", "RadioCounter"))
    assert done.returncode != 0 and "unknown target 'frobnicate'" in done.stderr


def test_negative_seed_and_boot_time(sim_app):
    t = Tossim([], app=sim_app("tests/RadioCounter"), motes=2)
    with pytest.raises(SimError, match="negative"):
        t.randomSeed(-1)
    with pytest.raises(SimError, match="negative"):
        t.getNode(0).bootAtTime(-5)
