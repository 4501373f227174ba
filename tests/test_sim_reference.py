"""The simulator's results, bit for bit, against a reference recorded before
the light-grid room became a plug-in of the simulator (tests/data/
sim_reference.json): a change that is meant to move code, not to change
what a run does, must reproduce every figure exactly. Regenerate only for a
change that means to alter results:

    PYTHONPATH=tools:tossim/python .venv/bin/python tests/test_sim_reference.py
"""

import json
import os
import re
import subprocess
import sys
import tempfile

if __name__ == "__main__":
    sys.path[:0] = [os.path.join(os.path.dirname(os.path.abspath(__file__)), p)
                    for p in ("../tools", "../tossim/python")]

from drl import experiment, paths, simrun  # noqa: E402

REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "sim_reference.json")
WALL_CLOCK = ("wall_seconds", "events_per_second", "sim_to_wall")
ITERATIONS = 400

# (learner, setting, simapp options)
SIMAPP_RUNS = [(alg, setting, ["--environment", env, "--seed", str(seed), "--iterations", str(ITERATIONS),
                               "--window", "100", "--per-mote"])
               for alg in ("il", "cql", "dvf") for setting in ("1", "2")
               for env, seed in (("deterministic", 1), ("partial", 2))]
SIMAPP_RUNS += [
    ("il", "2", ["--seed", "3", "--iterations", str(ITERATIONS), "--channel", "radio", "--loss", "0.05",
                 "--reboot", "2:150,3@40", "--snapshot", "0,199", "--per-mote"]),
    ("dvf", "1", ["--environment", "full", "--rho", "0.4", "--seed", "7", "--iterations", "250",
                  "--adversary", "replay"]),
    ("il", "lib/games/climbing.game", ["--seed", "5", "--iterations", "300", "--window", "100"]),
]
PLAIN_RUNS = [("Blink", ["--motes", "3", "--seconds", "20", "--per-mote"]),
              ("tests/RadioCounter", ["--motes", "4", "--seconds", "30", "--loss", "0.1", "--seed", "9",
                                      "--per-mote"])]
# (learner, setting, environment, seed, runs) for `lightgrid run --json`
CLI_RUNS = [("il", "1", "deterministic", 1, 2), ("cql", "2", "partial", 1, 1), ("dvf", "2", "deterministic", 2, 1)]


def setting_arg(setting):
    return os.path.join(paths.ROOT, setting) if "/" in setting else setting


def simapp_lines(sim_dir, args):
    done = subprocess.run([os.path.join(sim_dir, "simapp")] + args, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return [line for line in done.stdout.splitlines() if line.split(": ", 1)[0] not in WALL_CLOCK]


def lightgrid_build(alg, setting):
    return simrun.build("LightGrid", {"DRL": alg, "SETTING": setting_arg(setting)})


def simapp_results():
    out = {}
    for alg, setting, args in SIMAPP_RUNS:
        key = " ".join([alg, setting] + args)
        out[key] = simapp_lines(lightgrid_build(alg, setting), ["--setting", experiment.setting_file(
            setting_arg(setting))] + args)
    for app, args in PLAIN_RUNS:
        out[" ".join([app] + args)] = simapp_lines(simrun.build(app), args)
    return out


def python_api_results():
    from TOSSIM import Tossim
    t = Tossim([], app=lightgrid_build("il", "2"), motes=6)
    room = t.room()
    room.configure(experiment.setting_file("2"), environment="partial", rho=0.2, seed=4, iterations=200)
    t.randomSeed(4)
    for m in range(1, 6):
        t.getNode(m).bootAtTime(int(t.ticksPerSecond() * (0.1 + 0.0731 * m)))
    while room.active() and t.time() < 1000 * t.ticksPerSecond():
        t.runFor(1)
    return {"trace_hash": "%016x" % t.traceHash(), "events": t.eventsRun(), "stats": room.stats(),
            "motes": [room.mote(m) for m in range(1, 6)]}


def cli_results():
    out = {}
    for alg, setting, env, seed, runs in CLI_RUNS:
        with tempfile.TemporaryDirectory() as tmp:
            done = subprocess.run([os.path.join(paths.ROOT, "scripts", "lightgrid"), "run", "-a", alg, "-s", setting,
                                   "-e", env, "--seed", str(seed), "--runs", str(runs), "-n", str(ITERATIONS),
                                   "--no-energy", "--json", "-q", "-o", tmp, "-j", "1",
                                   "--evaluate-every", "0"],      # recorded on the online criterion
                                  capture_output=True, text=True, cwd=paths.ROOT)
            assert done.returncode == 0, done.stderr
            summary = json.loads(done.stdout)
            summary.pop("result_files", None)
            files = {}
            for name in sorted(os.listdir(tmp)):
                if name.endswith(".json") and not name.startswith("summary-"):
                    with open(os.path.join(tmp, name)) as f:
                        r = json.load(f)
                    r.pop("build_hash")     # a hash of the sources: moving code changes it
                    files[name.replace("-online-", "-")] = r    # named before the phases were the default
        out["%s %s %s seed%d x%d" % (alg, setting, env, seed, runs)] = {"summary": summary, "runs": files}
    return out


def results():
    return {"simapp": simapp_results(), "python_api": python_api_results(), "lightgrid_run": cli_results()}


def only_recorded(got, want):
    """got, less the keys the reference does not have: figures added since
    it was recorded are new, not different."""
    if isinstance(got, dict) and isinstance(want, dict):
        return {k: only_recorded(got[k], want[k]) for k in got if k in want}
    return got


def test_results_match_the_reference():
    with open(REFERENCE) as f:
        want = json.load(f)
    got = json.loads(json.dumps(results()))
    for part in want:
        for key in want[part]:
            assert only_recorded(got[part][key], want[part][key]) == want[part][key], \
                "%s: %s differs from the reference" % (part, key)
    assert got.keys() == want.keys()


def default_lto_flags():
    """SIM_LTO's default in sim.rules (the suite's own builds set it empty)."""
    with open(os.path.join(paths.ROOT, "support", "make", "sim.rules")) as f:
        found = re.search(r"^SIM_LTO \?= (.+)$", f.read(), re.M)
    assert found, "sim.rules sets no default SIM_LTO"
    return found.group(1).strip()


def test_link_time_optimisation_changes_no_output(tmp_path):
    """What `lightgrid run` and the sweeps run (SIM_LTO's default) against
    the suite's builds: the same figures and serial bytes, on a run that goes
    through the radio model, losses, a reboot and the stochastic room."""
    lto = default_lto_flags()
    assert "-flto" in lto
    setting = tmp_path / "lto-check.conf"       # a build directory of this test's own
    with open(experiment.setting_file("2")) as f:
        setting.write_text(f.read())
    args = ["--setting", str(setting), "--environment", "partial", "--seed", "4", "--iterations", "1500",
            "--channel", "radio", "--loss", "0.05", "--reboot", "2:700", "--per-mote", "--window", "100"]
    for alg in ("il", "cql"):
        outputs, binaries = [], []
        for flags in ("", lto):
            sim_dir = simrun.build("LightGrid", {"DRL": alg, "SETTING": str(setting), "SIM_LTO": flags})
            with open(os.path.join(sim_dir, "flags")) as f:
                assert ("-flto" in f.read()) == bool(flags)
            with open(os.path.join(sim_dir, "simapp"), "rb") as f:
                binaries.append(f.read())
            serial = tmp_path / ("serial-%s-%d" % (alg, len(outputs)))
            serial.mkdir()
            lines = simapp_lines(sim_dir, args + ["--serial-dir", str(serial)])
            outputs.append((lines, {p.name: p.read_bytes() for p in sorted(serial.iterdir())}))
        assert binaries[0] != binaries[1], "%s: the LTO build is the plain build" % alg
        assert outputs[1][1], "%s: no serial capture" % alg
        assert outputs[0] == outputs[1], "%s: the LTO build's run differs from the plain build's" % alg


if __name__ == "__main__":
    with open(REFERENCE, "w") as f:
        json.dump(results(), f, indent=1, sort_keys=True)
        f.write("\n")
    print("wrote", REFERENCE)
