"""lightgrid results (drl.results): the protocol's sweeps and the write-up's
statistics, on runs whose outcome the test decides."""

import copy
import json
import os
import subprocess

import pytest

from conftest import ROOT
from drl import experiment, learners, report, results

LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")


def test_the_rank_test_tells_apart_what_differs_and_not_what_does_not():
    p, below = results.rank_test([1, 2, 3, 4, 5] * 6, [1, 2, 3, 4, 5] * 6)
    assert p == pytest.approx(1.0) and below == pytest.approx(0.5)
    p, below = results.rank_test([500.0] * 30, [5000.0] * 20 + [float("inf")] * 10)
    assert p < 1e-6 and below == pytest.approx(1.0)
    # A run that never converged is slower than every one that did, ties count half.
    p, below = results.rank_test([float("inf")] * 10, [float("inf")] * 10)
    assert p == 1.0 and below == pytest.approx(0.5)


def test_the_plan_is_the_protocol():
    plan = results.plan()
    main = dict(plan)["main"]
    assert main[main.index("-a") + 1].split(",") == learners.names()
    assert main[main.index("-s") + 1] == "1,2,3,4" and main[main.index("--runs") + 1] == "2000"
    rho = dict(plan)["rho"]
    assert rho[rho.index("-a") + 1] == "il,dvf,optdrl,fmq" and rho[rho.index("--rho") + 1] == "0.1,0.2,0.3,0.4"
    sens = [args for name, args in plan if name == "sensitivity"]
    params = {a[a.index("--param") + 1].split("=")[0]: a[a.index("-a") + 1].split(",") for a in sens}
    # Each learner in the studies it declares, under the name its build uses
    # (CQL's own alpha; OptDRL has no learning rate, Boltzmann FMQ no epsilon).
    assert set(params) == {"DRL_GAMMA16", "DRL_ALPHA_SHIFT", "DRL_CQL_ALPHA_SHIFT", "DRL_EPSILON_FLOOR16"}
    assert params["DRL_CQL_ALPHA_SHIFT"] == ["cql"]
    assert not {"cql", "optdrl"} & set(params["DRL_ALPHA_SHIFT"]) and "fmqb" not in params["DRL_EPSILON_FLOOR16"]
    assert sorted(params["DRL_GAMMA16"]) == sorted(learners.names())
    # A learner's default value is its default build, which the main sweep runs: not run again,
    # but CQL's constant alpha (default 1/32) is neither of the study's values.
    values = {a[a.index("--param") + 1].split("=")[0]: a[a.index("--param") + 1].split("=")[1] for a in sens}
    assert values == {"DRL_GAMMA16": "58982", "DRL_ALPHA_SHIFT": "6", "DRL_CQL_ALPHA_SHIFT": "3,6",
                      "DRL_EPSILON_FLOOR16": "0"}
    assert all(a[a.index("--runs") + 1] == ("2000" if n == "main" else "200") and a[a.index("-n") + 1] == "60000"
               for n, a in plan)


@pytest.fixture(scope="module")
def template():
    return experiment.run(experiment.params("il", "2", iterations=600, seed=1))


def fake_runs(template, d, cases):
    """Result files made from one real run, with the outcomes the test wants:
    cases is [(algorithm, setting, environment, rho, defines, converged at or None, energy, runs)]."""
    os.makedirs(d, exist_ok=True)
    for alg, setting, env, rho, defines, at, energy, n in cases:
        for seed in range(1, n + 1):
            r = copy.deepcopy(template)
            p = experiment.params(alg, setting, env, rho, 60000, seed, defines=defines)
            r.update(p)
            r.update(converged=at is not None, convergence_iteration=at, setting_name="Setting %s" % setting)
            r["energy_joules"] = dict(r["energy_joules"], total=energy + seed % 3)
            experiment.write_result(r, os.path.join(d, experiment.run_name(p) + ".json"))
    experiment.write_table(d)


def test_the_write_up_states_what_the_runs_say(tmp_path, template):
    dirs = {n: str(tmp_path / n) for n in ("main", "rho", "sensitivity")}
    fake_runs(template, dirs["main"], [
        ("dvf", "2", "deterministic", 0.2, None, 500, 3000.0, 30),
        ("il", "2", "deterministic", 0.2, None, 5000, 3100.0, 30),
        ("optdrl", "2", "deterministic", 0.2, None, 500, 3000.0, 30),
        ("fmq", "2", "deterministic", 0.2, None, None, 3000.0, 30),
        ("cql", "2", "deterministic", 0.2, None, 1000, 9000.0, 30)])
    fake_runs(template, dirs["rho"], [("il", "2", "full", r, None, 1000 if r < 0.3 else None, 3000.0, 5)
                                      for r in results.RHOS])
    fake_runs(template, dirs["sensitivity"], [
        ("dvf", "2", "deterministic", 0.2, {"DRL_GAMMA16": "58982"}, None, 3000.0, 10),
        ("il", "2", "deterministic", 0.2, {"DRL_ALPHA_SHIFT": "6"}, 1000, 3000.0, 10),
        ("cql", "2", "deterministic", 0.2, {"DRL_CQL_ALPHA_SHIFT": "3"}, 500, 9000.0, 10),
        ("cql", "2", "deterministic", 0.2, {"DRL_CQL_ALPHA_SHIFT": "6"}, None, 9000.0, 10)])
    doc = tmp_path / "results.md"
    (tmp_path / "fig" / "rho").mkdir(parents=True)
    (tmp_path / "fig" / "rho" / "convergence-of-runs-gone.png").write_bytes(b"old")
    (tmp_path / "fig" / "rho" / "notes.txt").write_text("mine")
    written = results.write(dirs, str(doc), str(tmp_path / "fig"), side_runs=5, with_memory=False)
    # An older write-up's figure goes; what the write-up never makes stays.
    assert sorted(os.listdir(tmp_path / "fig" / "rho")) == sorted(
        [os.path.basename(w) for w in written if os.path.dirname(w) == str(tmp_path / "fig" / "rho")] + ["notes.txt"])
    text = doc.read_text()
    assert written[0] == str(doc) and all(os.path.exists(w) for w in written)
    assert "hold 30 runs per learner and setting, not the protocol's 2,000" in text
    assert "| DVF | Setting 2 | 30 | 100.0 % [88.6, 100.0] | 500 " in text
    assert "| FMQ | Setting 2 | 30 | 0.0 % [0.0, 11.4] | not reached |" in text
    assert "DVF converges faster than IL (p " in text and "spends less energy (-100" in text, text[-1500:]
    assert "DVF converges neither faster nor slower than OptDRL" in text
    assert "DVF converges faster than FMQ" in text
    assert "- Setting 2: IL, DVF, OptDRL, CQL in every run; FMQ never." in text
    row = [l for l in text.splitlines() if l.startswith("| IL | ") and "(n=5)" in l][0]
    assert row.count("100.0 %") == 3 and row.count("0.0 % [0.0, 43.4] (n=5)") == 2     # rho 0, 0.1, 0.2; 0.3, 0.4
    # The default value's point is the main sweep's first side_runs seeds of the same build.
    assert "| discount factor gamma | DVF | 0.5: 100.0 % [56.6, 100.0], median 500 (n=5) | " \
        "0.9: 0.0 % [0.0, 27.8], median not reached (n=10) |" in text
    assert "| learning rate alpha (floor) | IL | 1/8: 100.0 % [56.6, 100.0], median 5,000 (n=5) | " \
        "1/64: 100.0 % [72.2, 100.0], median 1,000 (n=10) |" in text
    assert "learning rate alpha (floor) | DVF" not in text          # no run of DVF at another alpha
    # CQL's alpha is a constant 1/32: neither column is its default build, which the note gives.
    assert "| learning rate alpha (floor) | CQL | 1/8: 100.0 % [72.2, 100.0], median 500 (n=10) | " \
        "1/64: 0.0 % [0.0, 27.8], median not reached (n=10) |" in text
    assert "CQL, learning rate alpha (floor): its default build's value is 1/32, in neither column; there " \
        "100.0 % [56.6, 100.0], median 1,000 (n=5)." in text
    sens = (tmp_path / "fig" / "sensitivity" / "report.md").read_text()
    assert "the main sweep's first 5 seeds of Setting 2 (the learners' default builds)" in sens
    assert "| DVF | default 32768 (0.5) | 5 |" in sens and "| DVF | 58982 (0.9) | 10 |" in sens
    assert os.path.isfile(tmp_path / "fig" / "main" / "report.md")
    # The tables behind the write-up are beside it, and seed a later protocol's sweep directories.
    main_rows = experiment.read_table(dirs["main"])
    assert experiment.read_table(str(tmp_path / "fig" / "main")) == main_rows
    assert str(tmp_path / "fig" / "main" / "runs.parquet") in written
    fresh = str(tmp_path / "again" / "main")
    archive = str(tmp_path / "fig" / "main" / "runs.parquet")
    assert results.seed_from_archive(fresh, archive) == len(main_rows) == 150
    assert experiment.read_table(fresh) == main_rows and os.listdir(fresh) == ["runs.parquet"]
    assert results.seed_from_archive(fresh, archive) == 0
    assert results.seed_from_archive(str(tmp_path / "again" / "rho"), str(tmp_path / "none.parquet")) == 0
    # An older protocol's run of the default value under its -D would count twice: refused, nothing written.
    fake_runs(template, dirs["sensitivity"], [("il", "2", "deterministic", 0.2, {"DRL_GAMMA16": "32768U"}, 500,
                                               3000.0, 1)])
    os.remove(doc)
    with pytest.raises(results.ResultsError, match="holds 1 run built at a learner's default value"):
        results.write(dirs, str(doc), str(tmp_path / "fig2"), side_runs=5, with_memory=False)
    assert not doc.exists() and not (tmp_path / "fig2").exists()


def test_a_results_directory_that_is_a_file_is_refused_before_anything_runs(tmp_path):
    (tmp_path / "f").write_text("")
    done = subprocess.run([LIGHTGRID, "results", "--out", str(tmp_path / "f")], capture_output=True, text=True)
    assert done.returncode == 2 and "--out" in done.stderr and "is a file" in done.stderr
    done = subprocess.run([LIGHTGRID, "results", "--write-only", "--out", str(tmp_path / "none"),
                           "--doc", str(tmp_path / "r.md"), "--figures", str(tmp_path / "fig")],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "holds no runs.parquet: run the sweeps first" in done.stderr
    assert not os.path.exists(tmp_path / "r.md")


def test_the_write_up_states_small_intervals_and_p_values_as_they_are():
    from drl.results import _p, _with_half
    assert [_with_half(3241.2271, h) for h in (0, 0.0123, 0.95, 0.996, 8.46, 9.96, 34.4)] == [
        ("3,241", "0"), ("3,241.227", "0.012"), ("3,241.23", "0.95"), ("3,241.2", "1.0"), ("3,241.2", "8.5"),
        ("3,241", "10"), ("3,241", "34")]
    assert _with_half(-23.4, 0.00001) == ("-23.4000", "< 0.0001")
    assert [_p(p) for p in (0.0, 5e-324, 2.4e-9, 0.32)] == ["p < 1e-10", "p < 1e-10", "p = 2.4e-09", "p = 0.32"]
