"""lightgrid report --to DIR (issue 11, item 4): every table and figure the
thesis reports, from runs.parquet, each with its sample size; Wilson
intervals on percentages; curves that only rise; learners in DRL_ORDER; bad
input refused in one line with exit status 2."""

import csv
import os
import shutil

import pandas
import pytest
from conftest import ROOT, one_error_line, run

from drl import chip, experiment, learners, report

LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def full_report(out, to, *extra):
    done = run([LIGHTGRID, "report", "--out", str(out), "--to", str(to)] + list(extra))
    assert done.returncode == 0, done.stderr
    return (to / "report.md").read_text()


def sections_state_n(md):
    """Every table's section (### heading) says n before its table."""
    parts = md.split("\n### ")[1:]
    assert parts
    for part in parts:
        if "| learner |" in part:
            assert "n = " in part.split("| learner |")[0], part[:200]


def in_drl_order(names):
    ranks = [learners.rank(n) for n in names]
    return ranks == sorted(ranks)


@pytest.fixture(scope="module")
def real_runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    # dvf first on the command line: the report's order is DRL_ORDER's, not the command's.
    done = run([LIGHTGRID, "run", "-a", "dvf,il", "-s", "2", "--runs", "3", "-n", "2000", "--quiet", "--out", str(out)])
    assert done.returncode == 0, done.stderr
    return out


def test_a_report_of_real_runs(real_runs, tmp_path):
    md = full_report(real_runs, tmp_path / "r")
    files = sorted(os.listdir(tmp_path / "r"))
    for name in ("report.md", "convergence.csv", "curves.csv", "messages.csv", "energy.csv", "application.csv",
                 "memory.csv"):
        assert name in files
    slug = "setting2-deterministic-ideal-n2000"
    for kind in ("convergence", "energy", "application"):
        png = tmp_path / "r" / ("%s-%s.png" % (kind, slug))
        assert png.read_bytes()[:4] == b"\x89PNG"
        assert "](%s)" % png.name in md
    sections_state_n(md)
    assert "n = 3 runs per learner, 6 in all" in md
    # No full-room runs, no -D parameters: the report says so instead of failing.
    assert "holds no runs in the fully stochastic room" in md
    assert md.count("The table holds no runs that differ only in") == 3

    conv = read_csv(tmp_path / "r" / "convergence.csv")
    assert [r["algorithm"] for r in conv] == ["il", "dvf"] and in_drl_order([r["algorithm"] for r in conv])
    table = pandas.read_parquet(real_runs / "runs.parquet")
    for r in conv:
        mine = table[table.algorithm == r["algorithm"]]
        assert int(r["runs"]) == len(mine) == 3
        assert int(r["converged"]) == int(mine.converged.sum())
        assert float(r["converged_ci_low"]) <= float(r["converged_percent"]) <= float(r["converged_ci_high"])
        if int(r["converged"]):
            its = sorted(mine[mine.converged].convergence_iteration)
            assert float(r["median_convergence_iteration"]) == pytest.approx(pandas.Series(its).median())
            assert float(r["convergence_iteration_q25"]) <= float(r["median_convergence_iteration"]) <= \
                float(r["convergence_iteration_q75"])
    rows = [l for l in md.splitlines() if l.startswith("| IL ") or l.startswith("| DVF ")]
    assert rows[0].startswith("| IL ") and rows[1].startswith("| DVF ")

    curves = read_csv(tmp_path / "r" / "curves.csv")
    for a in ("il", "dvf"):
        pts = [(int(r["iteration"]), float(r["converged_fraction"])) for r in curves if r["algorithm"] == a]
        assert pts[0] == (0, 0.0) and pts[-1][0] == 2000
        assert all(p[0] <= q[0] and p[1] <= q[1] for p, q in zip(pts, pts[1:]))
        assert pts[-1][1] == pytest.approx(int(next(r for r in conv if r["algorithm"] == a)["converged"]) / 3)

    for r in read_csv(tmp_path / "r" / "energy.csv"):
        parts = sum(float(r["energy_joules_" + p]) for p in ("cpu", "radio", "led"))
        assert float(r["energy_joules_total"]) == pytest.approx(parts, rel=1e-3)
    messages = {r["algorithm"]: r for r in read_csv(tmp_path / "r" / "messages.csv")}
    assert float(messages["il"]["messages_per_iteration"]) == 0
    assert float(messages["dvf"]["payload_bytes_sent_per_iteration"]) > 0
    assert messages["dvf"]["runs_with_bytes"] == "3"
    for r in read_csv(tmp_path / "r" / "application.csv"):
        for m in ("lit_once_percent", "dark_percent", "mean_global_reward"):
            assert float(r[m + "_ci_low"]) <= float(r[m]) <= float(r[m + "_ci_high"])
    dvf = table[table.algorithm == "dvf"]
    assert (dvf.messages_value_bytes_sent == dvf.messages_bytes_sent).all()      # its one kind, by name
    assert (dvf.messages_value_sent == dvf.messages_sent).all() and (dvf.radio_tx_bytes > dvf.messages_bytes_sent).all()
    assert float(messages["dvf"]["payload_bytes_sent_per_iteration"]) == pytest.approx(
        (dvf.messages_value_bytes_sent / dvf.iterations_run).mean())
    assert float(messages["dvf"]["radio_bytes_sent_per_iteration"]) == pytest.approx(
        (dvf.radio_tx_bytes / dvf.iterations_run).mean())
    memory = {r["algorithm"]: r for r in read_csv(tmp_path / "r" / "memory.csv")}
    assert memory["il"]["table_ram_bytes"] == "27"
    for a in ("il", "dvf"):
        rom, ram = chip.image_sizes(os.path.join(experiment.APP_DIR, "build", "%s-setting2-node" % a, "mica2",
                                                 "main.exe"))
        assert (memory[a]["mica2_rom_bytes"], memory[a]["mica2_ram_bytes"]) == (str(rom), str(ram))
        assert 10000 < rom < 128 * 1024 and int(memory[a]["learner_ram_bytes"]) < ram < 4096

    # The same table, the same files, byte for byte (no dates in the PNGs).
    full_report(real_runs, tmp_path / "again")
    for name in files:
        assert (tmp_path / "r" / name).read_bytes() == (tmp_path / "again" / name).read_bytes(), name


def test_a_report_from_summaries_alone(real_runs, tmp_path):
    only = tmp_path / "summaries"
    only.mkdir()
    for name in os.listdir(real_runs):
        if name.startswith("summary-"):
            shutil.copy(real_runs / name, only / name)
    md = full_report(only, tmp_path / "r", "--no-memory")
    assert "2 summaries (summary-*.json)" in md and "n = 3 runs per learner" in md
    conv = read_csv(tmp_path / "r" / "convergence.csv")
    assert [r["algorithm"] for r in conv] == ["il", "dvf"]
    assert all(r["convergence_iteration_q25"] == "" for r in conv)      # no per-run values, no IQR


def synthetic_runs(path):
    """A runs.parquet of a sweep in the full room over rho and two -D
    parameters, with evaluation phases and the online criterion's columns
    (what experiment.py writes once convergence is read on the evaluated
    greedy policy): the learners in reverse
    DRL_ORDER, convergence set so each case's count is known."""
    names = list(reversed(learners.names()[:3]))
    rows = []
    for a in names:
        for rho in (0.0, 0.2, 0.4):
            for define in ("-DDRL_GAMMA16=32768U", "-DDRL_GAMMA16=58982U", "-DDRL_ALPHA_SHIFT=3",
                           "-DDRL_ALPHA_SHIFT=6"):
                for seed in range(1, 5):
                    converged = seed <= 4 - int(rho * 10) // 2       # 4, 3, 2 of 4 runs as rho grows
                    rows.append({
                        "file": "%s-%g-%s-%d.json" % (a, rho, define, seed), "algorithm": a, "setting": "2",
                        "environment": "full", "rho": rho, "iterations": 1000, "seed": seed, "channel": "ideal",
                        "defines": define, "setting_name": "Setting 2", "converged": converged,
                        "evaluate_every": 250, "evaluate_steps": 5,
                        "convergence_iteration": 100 * seed if converged else None,
                        "online_converged": converged and seed > 1,
                        "online_convergence_iteration": 120 * seed if converged and seed > 1 else None,
                        "greedy_optimal_fraction": 0.5, "messages_per_iteration": 3.0,
                        "mean_global_reward": 1800.0 + seed, "cells_dark": 0.3, "cells_lit_once": 0.6,
                        "cells_overlit": 0.1, "lamp_energy": 1000, "energy_joules_total": None,
                        "energy_joules_cpu": None, "energy_joules_radio": 20.0, "energy_joules_led": 10.0})
    pandas.DataFrame(rows).to_parquet(path)
    return names


def test_rho_sensitivity_and_the_online_criterion_from_a_table(tmp_path):
    (tmp_path / "runs").mkdir()
    names = synthetic_runs(tmp_path / "runs" / "runs.parquet")
    md = full_report(tmp_path / "runs", tmp_path / "r", "--no-memory")
    sections_state_n(md)
    assert "online converged % [95 % CI]" in md
    rho = read_csv(tmp_path / "r" / "rho.csv")
    assert len(rho) == 3 * 3 * 4
    for define in {r["defines"] for r in rho}:          # a table per -D value, learners in DRL_ORDER
        mine = [r["algorithm"] for r in rho if r["defines"] == define]
        assert in_drl_order(mine) and mine[0] == names[-1]
    for r in rho:
        assert r["runs"] == "4"
        expected = {"0.0": 100.0, "0.2": 75.0, "0.4": 50.0}[r["rho"]]
        assert float(r["converged_percent"]) == expected
        assert float(r["converged_ci_low"]) <= expected <= float(r["converged_ci_high"])
    sens = read_csv(tmp_path / "r" / "sensitivity.csv")
    assert {r["parameter"] for r in sens} == {"DRL_GAMMA16", "DRL_ALPHA_SHIFT"}
    assert {r["value"] for r in sens if r["parameter"] == "DRL_ALPHA_SHIFT"} == {"3", "6"}
    assert "58982U (0.9)" in md and "6 (1/64)" in md
    assert "no runs that differ only in DRL_EPSILON_FLOOR16" in md
    # Runs with no -D are each learner's default point, in every study it takes.
    runs = pandas.read_parquet(tmp_path / "runs" / "runs.parquet")
    plain = runs[runs["defines"] == "-DDRL_ALPHA_SHIFT=6"].assign(defines="")
    (tmp_path / "more").mkdir()
    pandas.concat([runs[runs["defines"] == "-DDRL_GAMMA16=58982U"], plain]).to_parquet(
        tmp_path / "more" / "runs.parquet")
    more = full_report(tmp_path / "more", tmp_path / "m", "--no-memory")
    values = {(r["parameter"], r["value"]) for r in read_csv(tmp_path / "m" / "sensitivity.csv")}
    assert values == {("DRL_GAMMA16", "default 32768"), ("DRL_GAMMA16", "58982U")}
    assert "no runs that differ only in DRL_ALPHA_SHIFT" in more      # the default alone is no study
    pngs = [n for n in os.listdir(tmp_path / "r") if n.endswith(".png")]
    assert sum(n.startswith("rho-") for n in pngs) == 4           # one per -D value
    assert all("eval250x5" in n for n in pngs) and "evaluated every 250 iterations (5 steps)" in md
    assert sum(n.startswith("sensitivity-DRL_GAMMA16-") for n in pngs) == 3     # one per rho
    conv = read_csv(tmp_path / "r" / "convergence.csv")
    for r in conv:
        assert float(r["online_ci_low"]) <= float(r["online_converged_percent"]) <= float(r["online_ci_high"])
    energy = read_csv(tmp_path / "r" / "energy.csv")
    assert energy[0]["energy_joules_cpu"] == "" and energy[0]["energy_joules_radio"] == "20.0"


def test_wilson_intervals():
    assert report.wilson(0, 10)[0] == 0.0 and 0.0 < report.wilson(0, 10)[1] < 0.35
    assert report.wilson(10, 10) == (pytest.approx(0.7225, abs=1e-3), 1.0)
    lo, hi = report.wilson(50, 100)
    assert (lo, hi) == (pytest.approx(0.4038, abs=1e-3), pytest.approx(0.5962, abs=1e-3))


def bad_table(d):
    (d / "runs.parquet").write_bytes(b"PAR1 this is not a table")


def bad_summary(d):
    (d / "summary-il-setting2-deterministic-ideal.json").write_text("{\"algorithm\": ")


def wrong_columns(d):
    pandas.DataFrame({"algorithm": ["il"], "x": [1]}).to_parquet(d / "runs.parquet")


@pytest.mark.parametrize("make, extra, words", [
    (None, ["--bogus"], ["unrecognized arguments: --bogus"]),
    (None, ["--out", "{d}/missing"], ["does not exist"]),
    ("file", [], ["is not a directory"]),
    ("empty", [], ["no summary files"]),
    (bad_table, [], ["runs.parquet is not a readable Parquet table"]),
    (bad_summary, [], ["is not readable JSON"]),
    (wrong_columns, [], ["has no column", "converged"]),
    ("empty", ["--energy"], ["--to writes every table"]),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, make, extra, words):
    d = tmp_path / "results"
    if make == "file":
        d.write_text("not a directory")
    elif make is not None:
        d.mkdir()
        if callable(make):
            make(d)
    args = [a.replace("{d}", str(tmp_path)) for a in extra]
    done = run([LIGHTGRID, "report", "--out", str(d), "--to", str(tmp_path / "r")] + args)
    assert done.returncode == 2
    one_error_line(done, *words)
    assert not (tmp_path / "r" / "report.md").exists()


def test_the_terminal_table_refuses_a_corrupt_summary_in_one_line(tmp_path):
    bad_summary(tmp_path)
    done = run([LIGHTGRID, "report", "--out", str(tmp_path)])
    assert done.returncode == 2
    one_error_line(done, "is not readable JSON")


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads any directory")
def test_an_unreadable_results_directory(tmp_path):
    d = tmp_path / "results"
    d.mkdir()
    d.chmod(0)
    try:
        done = run([LIGHTGRID, "report", "--out", str(d), "--to", str(tmp_path / "r")])
    finally:
        d.chmod(0o755)
    assert done.returncode == 2
    one_error_line(done, "cannot be read")


def test_runs_with_evaluation_phases_report_the_final_phase(tmp_path):
    out = tmp_path / "runs"
    done = run([LIGHTGRID, "run", "-a", "il", "-s", "2", "--runs", "3", "-n", "1000", "--evaluate-every", "500",
                "--quiet", "--out", str(out)])
    assert done.returncode == 0, done.stderr
    md = full_report(out, tmp_path / "r", "--no-memory")
    assert "final evaluation optimal % [95 % CI]" in md
    row, = read_csv(tmp_path / "r" / "convergence.csv")
    optimal = pandas.read_parquet(out / "runs.parquet")["final_evaluation_optimal"].astype(bool).sum()
    assert float(row["final_evaluation_optimal_percent"]) == pytest.approx(100.0 * optimal / 3)
    assert float(row["final_evaluation_optimal_ci_low"]) <= float(row["final_evaluation_optimal_percent"]) \
        <= float(row["final_evaluation_optimal_ci_high"])


def test_a_share_that_is_not_all_or_none_never_reads_100_or_0():
    assert report._pct_ci(1999, 2000, unit=" %") == "99.95 % [99.7, 100.0]"
    assert report._pct_ci(2000, 2000, unit=" %") == "100.0 % [99.8, 100.0]"
    assert report._pct_ci(1, 20000).startswith("0.01 [")     # 0.005 %, not 0.0
    assert report._pct_ci(0, 5) == "0.0 [0.0, 43.4]" and report._pct_ci(0, 0) == "-"


def test_a_report_names_its_table_from_the_checkout_not_the_machine(tmp_path):
    from drl import paths
    assert report._shown(os.path.join(paths.ROOT, "results", "protocol", "main", "runs.parquet")) == \
        os.path.join("results", "protocol", "main", "runs.parquet")
    assert report._shown(str(tmp_path / "runs.parquet")) == str(tmp_path / "runs.parquet")     # outside: as it is
    assert report._shown(paths.ROOT + "-other/runs.parquet") == paths.ROOT + "-other/runs.parquet"
