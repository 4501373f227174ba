"""Handler tables (make mica2 handlers, tools/drl/handlers.py): measured on
the chip next to the image, checked for staleness, and turned into the
packet simulator's charge tables; what happens without one."""

import os
import shutil

import pytest

from drl import handlers, paths, simrun
from mica2_helpers import run_make

BLINK = os.path.join(paths.ROOT, "apps", "Blink")


def make(app_dir, *goals):
    return run_make(["-s"] + list(goals), cwd=app_dir)


@pytest.fixture(scope="module")
def blink_image():
    image_dir = simrun.handler_table("Blink")
    return image_dir


def test_the_table_names_tasks_vectors_and_sources(blink_image):
    table = handlers.read(os.path.join(blink_image, handlers.TABLE_NAME))
    h = table["handlers"]
    # Blink's 250 ms timer over the 5 s measured: 20 fires, each one run of
    # AlarmToTimerC's task and two Timer0 compares (one is capped at 230 ticks).
    assert h["task:HilTimerMilliC.AlarmToTimerC.fired"][0] == 20
    assert h["vector_15"][0] == 40
    assert h["boot"][0] == 1 and h["loop"][0] == 40
    assert all(cycles > 0 for _, cycles in h.values())
    sources = dict(table["sources"])
    assert "apps/Blink/BlinkC.nc" in sources and "tos/system/SchedulerBasicP.nc" in sources
    assert table["units"]["second_powered"] == pytest.approx(5.0, rel=1e-6)


def test_an_unchanged_image_is_not_measured_again(blink_image):
    done = make(BLINK, "mica2", "handlers")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "    up to date: build/mica2/handlers.tsv"


def test_a_missing_table_is_an_error_naming_the_image(blink_image, tmp_path):
    copy = tmp_path / "mica2"
    shutil.copytree(blink_image, copy)
    os.remove(copy / handlers.TABLE_NAME)
    with pytest.raises(handlers.HandlerError, match="no handler table for .*main.exe: run make mica2 handlers"):
        handlers.table_for(str(copy))


def test_a_table_is_stale_when_the_image_or_a_source_changed(blink_image, tmp_path):
    copy = tmp_path / "mica2"
    shutil.copytree(blink_image, copy)
    path = copy / handlers.TABLE_NAME
    text = path.read_text()
    line = [l for l in text.splitlines() if l.endswith(" apps/Blink/BlinkC.nc")][0]
    path.write_text(text.replace(line, "# source %s apps/Blink/BlinkC.nc" % ("0" * 64)))
    with pytest.raises(handlers.HandlerError, match="is stale: apps/Blink/BlinkC.nc changed since it was measured"):
        handlers.table_for(str(copy))
    path.write_text(text)
    handlers.table_for(str(copy))                          # as measured: fine
    with open(copy / "main.ihex", "a") as f:
        f.write(":00000001FF\n")
    with pytest.raises(handlers.HandlerError, match="is stale: the image in .* changed since it was measured"):
        handlers.table_for(str(copy))


def test_a_table_is_stale_when_the_chip_harness_changed(blink_image, monkeypatch):
    handlers.table_for(blink_image)
    monkeypatch.setattr(handlers, "harness_hash", lambda: "0" * 64)
    with pytest.raises(handlers.HandlerError, match="is stale: the chip harness .* changed since it was measured"):
        handlers.table_for(blink_image)


def test_charges_price_shared_tasks_by_the_simulators_ids(blink_image):
    sim_dir = simrun.build("Blink")
    table = handlers.table_for(blink_image)
    text, notes = handlers.charges(table, os.path.join(sim_dir, "app.c"))
    lines = dict((" ".join(l.split()[:2]), float(l.split()[2])) for l in text.splitlines()[2:])
    ids = handlers.tasks(os.path.join(sim_dir, "app.c"))
    fired = table["handlers"]["task:HilTimerMilliC.AlarmToTimerC.fired"]
    assert lines["task %d" % ids["HilTimerMilliC.AlarmToTimerC.fired"]] == pytest.approx(fired[1] / fired[0], abs=1e-3)
    # The compares and the scheduler's loop around their sleeps, per alarm.
    per_alarm = (table["handlers"]["vector_15"][1] + table["handlers"]["loop"][1]) / fired[0]
    assert lines["unit alarm"] == pytest.approx(per_alarm, abs=1e-3)
    assert notes == []


def test_a_chip_handler_with_no_counterpart_is_refused(blink_image, tmp_path):
    table = handlers.table_for(blink_image)
    table["handlers"]["vector_5"] = [3, 900]               # INT4: nothing in the simulator, nor the map
    with pytest.raises(handlers.HandlerError, match="handler vector_5 has no counterpart in the simulator"):
        handlers.charges(table, os.path.join(simrun.build("Blink"), "app.c"))


def test_simapp_without_charges_says_the_cpu_is_unknown(blink_image):
    sim_dir = simrun.build("Blink")
    res = simrun.batch(sim_dir, motes=1, seconds=2, per_mote=True)
    assert res["cpu_charges"] is None
    assert res["energy_joules_total"] is None
    charged = simrun.batch(sim_dir, motes=1, seconds=2, per_mote=True,
                           charges=handlers.charge_file(blink_image, sim_dir))
    assert float(charged["energy_joules_total"]) > 0


def test_simapp_refuses_a_bad_charge_table(tmp_path):
    bad = tmp_path / "bad.tsv"
    bad.write_text("# simulator charge table 1\nunit alarm lots\n")
    with pytest.raises(simrun.RunError, match="charge table .*bad.tsv, line 2: not 'unit NAME CYCLES'"):
        simrun.batch(simrun.build("Blink"), motes=1, seconds=1, charges=str(bad))


@pytest.mark.parametrize("app, goals, message", [
    ("Blink", ["handlers"], "the handler table is the Mica2 image's: make mica2 handlers"),
    ("RoomNode", ["mica2", "handlers"], "the room node's handler table is not measured"),
])
def test_make_handlers_refusals(app, goals, message):
    done = make(os.path.join(paths.ROOT, "apps", app), *goals)
    assert done.returncode != 0 and message in done.stderr
