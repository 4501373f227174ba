"""The light-grid application end to end in the simulator: IL learning, the
counters the motes report over serial against the simulator's own tallies,
reproducibility, and the `lightgrid run` / `watch` command line."""

import json
import os
import re

import pytest

from conftest import ROOT, run
from drl import dump, experiment, messages, room

LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")
SETTING2 = os.path.join(ROOT, "lib", "lightgrid", "settings", "setting2.conf")


def one_mote_setting(tmp_path, cost2):
    """Setting 2's weights with a single mote in the middle of the room."""
    text = open(SETTING2).read()
    text = re.sub(r"(?m)^motes = .*$", "motes = 1", text)
    text = re.sub(r"(?m)^mote\.[2-9] = .*\n", "", text)
    text = re.sub(r"(?m)^mote\.1 = .*$", "mote.1 = 5 5", text)
    text = re.sub(r"(?m)^cost\.2 = .*$", "cost.2 = %d" % cost2, text)
    text = re.sub(r"(?m)^stochastic_motes = .*$", "stochastic_motes = 1", text)
    path = tmp_path / ("one-mote-%d.conf" % cost2)
    path.write_text(text)
    return str(path)


@pytest.mark.slow
@pytest.mark.parametrize("cost2", [915, 1000])
def test_il_alone_in_the_room_learns_the_best_level(tmp_path, cost2):
    path = one_mote_setting(tmp_path, cost2)
    s = room.load_setting(path)
    rewards = [s.evaluate([a]).global_reward for a in range(3)]
    best = max(range(3), key=lambda a: rewards[a])
    assert sorted(rewards)[-1] > sorted(rewards)[-2]     # one best level (585 vs 510, or 510 vs 500)
    # Measured over 40 seeds: settled by iteration 651 (cost 915) and 3,495 (cost
    # 1000, a 10-unit margin); the dark state is only seen when the mote explores
    # level 0, and it takes most of the time.
    for seed in range(1, 11):
        r = experiment.run(experiment.params("il", path, iterations=5000, seed=seed))
        assert r["final_greedy_joint_action"] == str(best), (seed, rewards)
        assert r["converged"] and r["convergence_iteration"] < 4500, (seed, r["convergence_iteration"])


@pytest.mark.slow
def test_il_converges_on_setting_1_in_most_runs(tmp_path):
    # Measured over 200 runs of 60,000 iterations: all 200 converge on 02222,
    # median at iteration 21,653, the latest at 55,071.
    done = run([LIGHTGRID, "run", "-s", "1", "--runs", "10", "--seed", "1000", "--json", "--quiet",
                "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    s = json.loads(done.stdout)
    assert s["optimal_joint_actions"] == ["02222"]
    assert s["converged_fraction"] >= 0.8, s["greedy_joint_actions"]
    assert s["greedy_joint_actions"].get("02222", 0) >= 8
    assert s["median_convergence_iteration"] < 50000


@pytest.fixture(scope="module")
def short_run():
    # Without evaluation phases: the last one plays after the final report.
    return experiment.run(experiment.params("il", "2", iterations=2500, seed=3, energy=True, evaluate_every=0))


def test_serial_counters_equal_the_simulators_tallies(short_run):
    r = short_run
    assert r["corrupt_serial_frames"] == 0
    assert r["iterations_run"] == 2500
    assert len(r["motes"]) == 5
    for m in r["motes"]:
        final = m["final_report"]
        assert m["reports"] == 3                       # at 1000, 2000 and the last iteration
        assert final["flags"] & 2                      # LIGHTGRID_FINAL
        assert final["iteration"] == m["room"]["observations"] == 2500
        assert final["reward_total"] == m["room"]["reward_sum"]
        assert final["state"] == m["room"]["state"]
        assert final["overruns"] == 0
        # The radio is switched off before the final report, so its time is the whole run's.
        assert abs(final["radio_rx_ms"] - 1000 * m["seconds"]["radio_rx"]) <= 1
        assert abs(final["radio_tx_ms"] - 1000 * m["seconds"]["radio_tx"]) <= 1
        # The CPU goes on working after it wrote the report: sending it and the
        # traffic reports after it (the learner's kinds and the room's three),
        # a few dozen events of 500 cycles (68 us) each per report.
        assert 0 <= 1000 * m["seconds"]["cpu_active"] - final["cpu_ms"] < 20
        assert final["lost"] == 0
        # The built-in room starts every iteration for every mote: one start per
        # iteration (the experiment's motes all boot before the first).
        assert m["room_traffic"]["beacon"]["received"] == 2500
        sent = sum(t["sent"] for t in m["traffic"])
        received = sum(t["received"] for t in m["traffic"])
        assert sent == m["radio"]["tx_packets"]
        assert received == m["radio"]["rx_packets"]
    assert r["messages"]["sent"] == 0                  # IL does not talk


def test_room_metrics_are_consistent(short_run):
    r = short_run
    cells = r["cells"]
    assert cells["dark"] + cells["lit_once"] + cells["overlit"] == pytest.approx(1.0, abs=1e-5)
    total_local = sum(m["room"]["reward_sum"] for m in r["motes"])
    assert total_local == pytest.approx(r["mean_global_reward"] * 2500, abs=1)   # local rewards add up to R
    windows = r["windows"]
    assert [w["start"] for w in windows] == [0, 1000, 2000]
    greedy = sum(w["greedy_optimal"] * n for w, n in zip(windows, (1000, 1000, 500))) / 2500
    assert greedy == pytest.approx(r["greedy_optimal_fraction"], abs=1e-5)
    e = r["energy_joules"]
    assert e["total"] == pytest.approx(e["cpu"] + e["radio"] + e["led"], rel=1e-6)


def test_cpu_energy_is_charged_from_the_chip_or_unknown(short_run):
    # With energy, every mote's CPU is charged per handler run from the IL
    # image's handler table, and each task run the simulator makes is priced.
    assert short_run["cpu_energy"].startswith("charged per handler run from apps/LightGrid/build/il-setting2/")
    for m in short_run["motes"]:
        assert m["cpu_cycles"] > 0 and m["uncharged_task_runs"] == 0
        assert 0 < m["seconds"]["cpu_active"] < 0.2 * (m["seconds"]["cpu_active"] + m["seconds"]["cpu_sleep"])
        # the mote's own report of its CPU time (ActivityTime) is the ledger's
        assert m["final_report"]["cpu_ms"] == pytest.approx(1000 * m["seconds"]["cpu_active"], rel=0.01)
    # Without, the CPU and the total are unknown; the radio and LEDs are not.
    r = experiment.run(experiment.params("il", "2", iterations=300, seed=3))
    assert r["cpu_energy"] == "unknown: not asked for"
    assert r["energy_joules"]["cpu"] is None and r["energy_joules"]["total"] is None
    assert r["energy_joules"]["led"] > 0
    assert all(m["final_report"]["cpu_ms"] == 0xFFFFFFFF for m in r["motes"])   # ACTIVITY_TIME_UNKNOWN
    # The centralized learner has no Mica2 image to measure.
    assert experiment.cpu_charges("central", "2")[1].startswith("the central learner does not run on a Mica2")


def test_same_run_twice_gives_identical_result_files(tmp_path):
    args = ["run", "--runs", "2", "--iterations", "3000", "--seed", "11", "--quiet"]
    for out in ("a", "b"):
        done = run([LIGHTGRID] + args + ["--out", str(tmp_path / out)])
        assert done.returncode == 0, done.stderr
    names = sorted(os.listdir(tmp_path / "a"))
    assert names == sorted(os.listdir(tmp_path / "b")) and len(names) == 4   # two runs, the summary, the table
    for n in names:
        assert (tmp_path / "a" / n).read_bytes() == (tmp_path / "b" / n).read_bytes(), n


def test_another_seed_gives_another_run():
    a = experiment.run(experiment.params("il", "2", iterations=1500, seed=1))
    b = experiment.run(experiment.params("il", "2", iterations=1500, seed=2))
    assert a["trace_hash"] != b["trace_hash"] or a["motes"] != b["motes"]


def test_run_json_summary(tmp_path):
    done = run([LIGHTGRID, "run", "--runs", "3", "--iterations", "4000", "--json", "--quiet",
                "--environment", "full", "--rho", "0.1", "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    s = json.loads(done.stdout)
    for key in ("algorithm", "setting", "environment", "runs", "iterations", "converged_fraction",
                "median_convergence_iteration", "messages_per_iteration", "energy_joules_total",
                "mean_global_reward", "optimal_joint_actions", "greedy_joint_actions"):
        assert key in s, key
    assert (s["algorithm"], s["setting"], s["environment"], s["runs"], s["iterations"]) == \
        ("il", "2", "full", 3, 4000)
    assert s["rho"] == 0.1
    assert s["optimal_joint_actions"] == ["02222", "11122"]
    assert sum(s["greedy_joint_actions"].values()) == 3
    assert s["energy_joules_total"] > 0 and s["messages_per_iteration"] == 0
    files = [os.path.join(str(tmp_path), f) for f in s["result_files"]]
    assert len(files) == 3 and all(os.path.isfile(f) for f in files)
    first = json.load(open(files[0]))
    assert first["environment"] == "full" and first["rho"] == 0.1 and first["seed"] == 1


def test_run_resumes_from_existing_result_files(tmp_path):
    args = [LIGHTGRID, "run", "--runs", "2", "--iterations", "1000", "--quiet", "--out", str(tmp_path)]
    assert run(args).returncode == 0
    path = tmp_path / "il-setting2-deterministic-ideal-seed1.json"
    stamp = os.stat(path).st_mtime_ns
    assert run(args + ["--runs", "3"]).returncode == 0
    assert os.stat(path).st_mtime_ns == stamp          # not run again
    assert (tmp_path / "il-setting2-deterministic-ideal-seed3.json").exists()


@pytest.mark.parametrize("args, message", [
    (["--setting", "9"], "no setting '9'"),
    (["--algorithm", "nope"], "no algorithm 'nope'"),
    (["--environment", "windy"], "no environment 'windy'"),
    (["--rho", "1.5"], "outside [0, 1]"),
    (["--iterations", "0"], "must be positive"),
    (["--runs", "x"], "'x' is not a int"),
])
def test_run_rejects_bad_flags(tmp_path, args, message):
    done = run([LIGHTGRID, "run", "--out", str(tmp_path)] + args)
    assert done.returncode == 2
    assert message in done.stderr and done.stderr.count("\n") == 1, done.stderr
    assert not os.listdir(tmp_path)


def test_run_rejects_a_broken_setting_file_with_the_loaders_message(tmp_path):
    bad = tmp_path / "bad.conf"
    bad.write_text(open(SETTING2).read().replace("reward.overlit = 60", "reward.overlit = 6x"))
    done = run([LIGHTGRID, "run", "--setting", str(bad), "--out", str(tmp_path / "out")])
    assert done.returncode == 2
    assert "bad.conf" in done.stderr and "reward.overlit" in done.stderr and "6x" in done.stderr


def test_watch_draws_the_room_as_text():
    done = run([LIGHTGRID, "watch", "--iterations", "2000", "--at", "0,1999"])
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "iteration 0:" in out and "iteration 1999:" in out
    grid = [line for line in out.splitlines() if re.match(r"^  [.o#0-9](?: [.o#0-9]){9}", line)]
    assert len(grid) == 20                             # two 10 x 10 rooms
    assert all(sum(line[:21].count(str(k)) for k in range(1, 6)) <= 2 for line in grid)


def test_watch_png(tmp_path):
    png = tmp_path / "watch.png"
    done = run([LIGHTGRID, "watch", "--iterations", "500", "--at", "0,499", "--png", str(png)])
    assert done.returncode == 0, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_watch_rejects_an_iteration_past_the_end():
    done = run([LIGHTGRID, "watch", "--iterations", "100", "--at", "100"])
    assert done.returncode == 2 and "not below --iterations" in done.stderr


def test_python_api_runs_the_room():
    import TOSSIM
    sim_dir = experiment.build("il", "2")
    t = TOSSIM.Tossim([], app=sim_dir, motes=6)
    t.randomSeed(5)
    t.room().configure(SETTING2, "partial", 0.3, seed=5, iterations=400)
    with pytest.raises(TOSSIM.SimError, match="environment 'windy'"):
        t.room().configure(SETTING2, "windy")
    assert t.room().active()
    for k in range(1, 6):
        t.getNode(k).bootAtTime(int(t.ticksPerSecond() * 0.01 * k))
    t.runFor(400 * 0.25 + 5)
    st = t.room().stats()
    assert st["iterations"] == 400
    for k in range(1, 6):
        assert t.getNode(k).getVariable("LightGridP.completed").getData() == 400
        assert t.getNode(k).getVariable("LightGridP.rewardTotal").getData() == t.room().mote(k)["reward_sum"]
    assert t.getNode(0).getVariable("LightGridP.completed").getData() == 0   # the room's node


def test_report_tables_the_summaries(tmp_path):
    done = run([LIGHTGRID, "run", "-a", "il,gr", "--runs", "2", "--iterations", "500", "--quiet",
                "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    png = tmp_path / "curves.png"
    done = run([LIGHTGRID, "report", "--out", str(tmp_path), "--png", str(png)])
    assert done.returncode == 0, done.stderr
    lines = [l for l in done.stdout.splitlines() if l.startswith("| il ") or l.startswith("| gr ")]
    assert len(lines) == 2
    il = [c.strip() for c in lines[0].strip("|").split("|")]
    assert il[:3] == ["il", "2", "2"]
    assert il[5] == "0.00" and il[8] == "27"          # no messages; 18 B of Q-table and 9 visit counts
    gr = [c.strip() for c in lines[1].strip("|").split("|")]
    assert gr[5] == "5.00"
    assert png.read_bytes()[:4] == b"\x89PNG"
    done = run([LIGHTGRID, "report", "--out", str(tmp_path), "--format", "csv"])
    assert done.stdout.splitlines()[0].startswith("algorithm,setting,environment")


def test_report_without_runs_says_so(tmp_path):
    done = run([LIGHTGRID, "report", "--out", str(tmp_path)])
    assert done.returncode == 2 and "no summary files" in done.stderr


def test_loss_needs_the_radio(tmp_path):
    done = run([LIGHTGRID, "run", "--loss", "0.2", "--out", str(tmp_path)])
    assert done.returncode == 2 and "needs the packet-level radio" in done.stderr


def test_report_energy_splits_cpu_radio_and_leds(tmp_path):
    done = run([LIGHTGRID, "run", "-a", "il,central", "-s", "2", "--runs", "1", "-n", "500", "--quiet",
                "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    done = run([LIGHTGRID, "report", "--energy", "--out", str(tmp_path)])
    assert done.returncode == 0, done.stderr
    rows = {l.split(" | ")[0][2:]: l.split(" | ")[1].rstrip(" |") for l in done.stdout.splitlines()
            if l.startswith("| il ") or l.startswith("| central ")}
    total, parts = rows["il"].split(" (")
    cpu, radio, leds = (float(x) for x in parts.rstrip(")").split(" + "))
    assert abs(float(total) - (cpu + radio + leds)) <= 1.5 and cpu > 0 and radio > 0 and leds > 0
    assert rows["central"].startswith("CPU unknown + ")


# --- results that cannot lie (issue 11, item 3) ------------------------------------

def sweep_of(*cases, iterations=300):
    """Run parameters of (algorithm, setting, seed) cases, without energy."""
    return [experiment.params(a, s, iterations=iterations, seed=seed) for a, s, seed in cases]


def test_editing_a_setting_file_reruns_exactly_its_runs_and_a_stale_result_is_replaced(tmp_path):
    from drl import runner
    copy = tmp_path / "room.conf"
    copy.write_text(open(SETTING2).read())
    runs = sweep_of(("il", str(copy), 1), ("il", str(copy), 2), ("il", "2", 1))
    out = str(tmp_path / "out")
    os.makedirs(out)
    stats = {}
    first = runner.run_all(runs, out, stats=stats)
    assert stats == {"reused": 0, "rerun": 0, "new": 3}
    names = {experiment.run_name(p): p for p in runs}
    stamps = {n: os.stat(os.path.join(out, n + ".json")).st_mtime_ns for n in names}
    assert runner.run_all(runs, out, stats=stats) == first and stats == {"reused": 3, "rerun": 0, "new": 0}
    assert {n: os.stat(os.path.join(out, n + ".json")).st_mtime_ns for n in names} == stamps
    # A result another build wrote (its hash differs) is stale: run again, replaced.
    mine = [n for n in names if n.startswith("il-room-")]
    plain = experiment.run_name(runs[2])
    path = os.path.join(out, plain + ".json")
    r = json.load(open(path))
    good = r["build_hash"]
    r["build_hash"] = "0" * 16
    experiment.write_result(r, path)
    runner.run_all(runs, out, stats=stats)
    assert stats == {"reused": 2, "rerun": 1, "new": 0}
    assert json.load(open(path))["build_hash"] == good
    # Editing the setting file's text reruns its two runs, and only those.
    copy.write_text(open(SETTING2).read().replace("reward.overlit = 60", "reward.overlit = 120"))
    stamps = {n: os.stat(os.path.join(out, n + ".json")).st_mtime_ns for n in names}
    again = runner.run_all(runs, out, stats=stats)
    assert stats == {"reused": 1, "rerun": 2, "new": 0}
    assert os.stat(path).st_mtime_ns == stamps[plain]
    for n in mine:
        assert os.stat(os.path.join(out, n + ".json")).st_mtime_ns != stamps[n]
        assert again[n]["build_hash"] != first[n]["build_hash"]
        assert again[n]["params_hash"] == first[n]["params_hash"]
    assert not [n for n in os.listdir(out) if n.endswith(".tmp")]


def test_two_clones_of_the_tree_hash_a_build_alike(tmp_path):
    # The flags and the generated headers name the checkout's path; the hash must not see it.
    import shutil
    from drl import paths
    sim_dir = experiment.build("gr", "2")
    copy = tmp_path / "gr-setting2"
    shutil.copytree(os.path.dirname(sim_dir), copy, symlinks=True)
    moved = 0
    for f in [copy / "sim" / "flags"] + sorted((copy / "gen").iterdir()):
        text = f.read_text()
        moved += paths.ROOT in text
        f.write_text(text.replace(paths.ROOT, "."))        # what the hash reads of any clone's
    assert moved >= 2
    setting = experiment.setting_file("2")
    assert experiment.build_hash("gr", str(copy / "sim"), setting) == experiment.build_hash("gr", sim_dir, setting)


def test_the_table_alone_is_a_cache_on_the_same_terms_as_the_files(tmp_path):
    # What lets docs/results/ carry the protocol's runs as tables, without their result files.
    from drl import runner
    runs = sweep_of(("gr", "2", 1), ("gr", "2", 2), ("il", "2", 1))
    out = str(tmp_path)
    first = runner.run_all(runs, out)
    assert experiment.write_table(out) == 3
    table = experiment.read_table(out)
    for name, r in first.items():
        row = table[name + ".json"]
        assert experiment.table_row(experiment.result_from_row(row), name + ".json") == row
    optimal = room.load_setting(experiment.setting_file("2")).optimal_set()[1]
    summary = experiment.summarize([first[experiment.run_name(p)] for p in runs[:2]], optimal)
    for name in first:
        os.remove(os.path.join(out, name + ".json"))
    stats = {}
    again = runner.run_all(runs, out, stats=stats)
    assert stats == {"reused": 3, "rerun": 0, "new": 0} and not [n for n in os.listdir(out) if n.endswith(".json")]
    assert experiment.summarize([again[experiment.run_name(p)] for p in runs[:2]], optimal) == summary
    # Rewriting the table keeps the rows whose runs have no file, beside the ones that do.
    more = sweep_of(("il", "2", 2))
    runner.run_all(more, out)
    experiment.write_table(out)
    assert sorted(experiment.read_table(out)) == sorted(experiment.run_name(p) + ".json" for p in runs + more)
    # A row of another build is stale: run again.
    import pyarrow
    import pyarrow.parquet
    rows = list(experiment.read_table(out).values())
    for r in rows:
        r["build_hash"] = "0" * 16 if r["algorithm"] == "il" else r["build_hash"]
    pyarrow.parquet.write_table(pyarrow.Table.from_pylist(rows), os.path.join(out, experiment.TABLE))
    os.remove(os.path.join(out, experiment.run_name(more[0]) + ".json"))
    runner.run_all(runs + more, out, stats=stats)
    assert stats == {"reused": 2, "rerun": 2, "new": 0}
    # A corrupt table is no cache: the files alone say what is done.
    open(os.path.join(out, experiment.TABLE), "w").write("not parquet")
    runner.run_all(runs, out, stats=stats)
    assert stats == {"reused": 1, "rerun": 0, "new": 2}


def test_editing_a_learner_source_reruns_that_learners_runs_only(tmp_path, monkeypatch):
    from drl import runner
    il_source = os.path.join("lib", "drl", "il", "LearnerC.nc")
    assert il_source in experiment.build_inputs("il")
    assert il_source not in experiment.build_inputs("gr")          # another learner's directory
    assert os.path.join("lib", "drl", "Drl.h") in experiment.build_inputs("gr")
    runs = sweep_of(("il", "2", 1), ("gr", "2", 1), ("il", "2", 2))
    out = str(tmp_path)
    stats = {}
    first = runner.run_all(runs, out, stats=stats)
    assert stats["new"] == 3
    # As if il's configuration had been edited: its digest changes.
    real = experiment.file_digest
    monkeypatch.setattr(experiment, "file_digest", lambda path: real(path) + (
        "-edited" if path.endswith(il_source) else ""))
    again = runner.run_all(runs, out, stats=stats)
    assert stats == {"reused": 1, "rerun": 2, "new": 0}
    il = experiment.run_name(runs[0])
    assert again[il]["build_hash"] != first[il]["build_hash"]
    gr = experiment.run_name(runs[1])
    assert again[gr] == first[gr]
    # The run itself is the same firmware here, so the same result but its hash.
    assert {k: v for k, v in again[il].items() if k != "build_hash"} == \
        {k: v for k, v in first[il].items() if k != "build_hash"}


def test_same_named_setting_files_keep_separate_builds_results_and_a_table(tmp_path):
    import pandas
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir(), b.mkdir()
    (a / "room.conf").write_text(open(SETTING2).read())
    one = one_mote_setting(tmp_path, 915)
    os.replace(one, b / "room.conf")
    out = tmp_path / "out"
    done = run([LIGHTGRID, "run", "-s", "%s,%s" % (a / "room.conf", b / "room.conf"),
                "--runs", "3", "-n", "300", "--no-energy", "--json", "--out", str(out)])
    assert done.returncode == 0, done.stderr
    assert done.stderr.strip().splitlines()[-1] == \
        "lightgrid: 6 runs: 0 reused (current results), 0 rerun (stale: another build or parameters), 6 new"
    summaries = json.loads(done.stdout)
    files = [f for s in summaries for f in s["result_files"]]
    assert len(files) == len(set(files)) == 6
    motes = {}
    for s in summaries:
        for f in s["result_files"]:
            r = json.load(open(out / f))
            assert r["setting"] == s["setting"]
            motes[(s["algorithm"], s["setting"])] = len(r["motes"])
    # Each its own build: five motes in a's room, one in b's.
    assert motes == {("il", str(a / "room.conf")): 5, ("il", str(b / "room.conf")): 1}
    table = pandas.read_parquet(out / "runs.parquet")
    assert len(table) == 6 and sorted(table["file"]) == sorted(files)
    for column in ("algorithm", "setting", "seed", "iterations", "converged", "convergence_iteration",
                   "greedy_optimal_fraction", "mean_global_reward", "cells_dark", "messages_per_iteration",
                   "energy_joules_radio", "energy_joules_cpu", "lamp_energy", "build_hash", "params_hash"):
        assert column in table.columns, column
    assert "motes" not in table.columns and "windows" not in table.columns
    row = table[table["file"] == files[0]].iloc[0]
    r = json.load(open(out / files[0]))
    assert row["mean_global_reward"] == r["mean_global_reward"] and row["build_hash"] == r["build_hash"]
    assert row["cells_lit_once"] == r["cells"]["lit_once"]


def test_serial_reports_keep_what_a_result_takes_from_every_report():
    """The run's decoder keeps the count of status reports, the last one and
    the last traffic report of each kind; the general decoder (dump), over
    every report, gives the same; a report of the wrong size and a bad CRC
    are counted corrupt."""
    from tinyos import serial
    status_cls, traffic_cls = experiment.message_classes()

    def report(cls, **values):
        m = cls()
        for k, v in values.items():
            getattr(m, "set_" + k)(v)
        return serial.encode_am(cls.get_amType(), bytes(m.dataGet()))

    stream = b"".join([
        report(status_cls, iteration=10), report(traffic_cls, kind=1, sent=3),
        report(traffic_cls, kind=0x41, sent=1), report(traffic_cls, kind=1, sent=4),
        serial.encode_am(status_cls.get_amType(), b"\x00" * 3),          # too short a status
        report(status_cls, iteration=20)[:-3] + b"\x00\x00\x7e",          # a bad CRC
        report(traffic_cls, kind=0x80, sent=9), report(status_cls, iteration=30),
        report(traffic_cls, kind=1, sent=5)])
    count, final, traffic, corrupt = experiment.serial_reports(stream, status_cls, traffic_cls)
    assert (count, final["iteration"], corrupt) == (2, 30, 2)
    assert [(t["kind"], t["sent"]) for t in traffic] == [(1, 5), (0x41, 1), (0x80, 9)]
    every = [r for r in dump.decode_stream(stream, traffic_cls)[0] if r["am_type"] == traffic_cls.get_amType()]
    for evaluation in (False, True):
        kept = experiment.last_traffic_by_kind(traffic, evaluation)
        expected = [[(k, {f: t[f] for f in messages.fields(traffic_cls)}) for k, t in part.items()]
                    for part in experiment.last_traffic_by_kind(every, evaluation)]
        assert [list(part.items()) for part in kept] == expected     # in the same order too


def test_a_sweep_keeps_a_compact_result_that_gives_the_same_row_and_summary(tmp_path):
    from drl import runner
    runs = [experiment.params("il", 2, iterations=2000, seed=s) for s in (1, 2)]
    kept = runner.run_all(runs, str(tmp_path))
    for p in runs:
        name = experiment.run_name(p)
        with open(tmp_path / (name + ".json")) as f:
            whole = json.load(f)
        assert "motes" in whole and "motes" not in kept[name] and "windows" not in kept[name]
        assert experiment.table_row(kept[name], "f") == experiment.table_row(whole, "f")
    wholes = [json.load(open(tmp_path / (experiment.run_name(p) + ".json"))) for p in runs]
    optimal = room.load_setting(experiment.setting_file("2")).optimal_set()[1]
    assert experiment.summarize([kept[experiment.run_name(p)] for p in runs], optimal) == \
        experiment.summarize(wholes, optimal)
