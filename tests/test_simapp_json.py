"""simapp --json: one JSON object holding what the text says, which is what
the Python tools read (tools/drl/simrun.py)."""

import json
import math
import os
import subprocess

from drl import experiment, simrun

SETTING2 = experiment.setting_file("2")
ROOM_RUN = ["--setting", SETTING2, "--iterations", "300", "--seed", "4", "--channel", "radio",
            "--window", "100", "--snapshot", "0,150", "--reboot", "2:100,3@20", "--adversary", "replay",
            "--per-mote"]
# What the tools read (experiment.result_of, cli, energy, bench, ckptbench, radiocmp, tests).
CORE_KEYS = {"motes", "seed", "channel", "sim_seconds", "events", "wall_seconds", "trace_hash", "tx_packets",
             "rx_packets", "rx_collided", "rx_lost", "energy_joules_total", "cpu_charges", "per_mote",
             "adversary_sent", "adversary_taken", "reboot", "reboots"}
MOTE_KEYS = {"mote", "tx", "rx", "collided", "lost", "missed", "tx_bytes", "energy_j", "cpu_j", "radio_j",
             "led_j", "cpu_active_s", "cpu_sleep_s", "radio_tx_s", "radio_rx_s", "radio_off_s", "cpu_cycles",
             "uncharged_runs", "reboots", "eeprom_programmed", "eeprom_cell_max"}
ROOM_KEYS = {"setting", "iterations", "converged_at", "final_greedy", "greedy_optimal_fraction",
             "performed_optimal_fraction", "mean_global_reward", "dark_fraction", "lit_once_fraction",
             "overlit_fraction", "lamp_energy", "missing_acts", "idle_beacons", "optimal_joint_actions",
             "motes", "windows", "snapshots"}
WALL_CLOCK = ("wall_seconds", "events_per_second", "sim_to_wall")


def simapp(sim_dir, *args):
    done = subprocess.run([os.path.join(sim_dir, "simapp")] + list(args), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def same(text, value):
    """A text figure and its JSON value say the same thing."""
    if value is None:
        return text in ("nan", "-nan") or text.startswith("none (")
    if isinstance(value, str):
        return text == value
    return float(text) == value and (isinstance(value, float) or text == str(value))


def pairs(rest):
    words = rest.split()
    return dict(zip(words[::2], words[1::2]))


def check_agree(text, obj):
    room = obj.get("room", {})
    motes = {m["mote"]: m for m in obj["per_mote"]}
    seen = set()
    for line in text.splitlines():
        name, value = line.split(": ", 1)
        if name in WALL_CLOCK:
            continue
        if name.startswith("mote "):
            m = motes[int(name.split()[1])]
            assert pairs(value).keys() == set(m) - {"mote"}
            for k, v in pairs(value).items():
                assert same(v, m[k]), (name, k, v, m[k])
        elif name.startswith("room mote "):
            m = room["motes"][int(name.split()[2]) - 1]
            for k, v in pairs(value).items():
                assert same(v, m[k]), (name, k)
        elif name.startswith("window "):
            w = room["windows"][int(name.split()[1])]
            for k, v in pairs(value).items():
                assert same(v, w[k]), (name, k)
        elif name.startswith("snapshot "):
            s = next(s for s in room["snapshots"] if s["iteration"] == int(name.split()[1]))
            v = pairs(value)
            assert (v["chosen"], v["performed"], v["greedy"], v["state"]) == \
                (s["chosen"], s["performed"], s["greedy"], s["state"])
            assert int(v["global"]) == s["global"] and [int(x) for x in v["local"].split(",")] == s["local"]
        elif name == "optimal_joint_actions":
            assert value.split(",") == room[name]
        else:
            where = obj if name in obj else room
            assert same(value, where[name]), (name, value, where[name])
            seen.add(name)
    assert seen == (set(obj) - {"per_mote", "room"} - set(WALL_CLOCK)) | \
        (set(room) - {"motes", "windows", "snapshots", "optimal_joint_actions"})


def test_the_json_holds_every_key_the_tools_read_and_agrees_with_the_text():
    sim_dir = experiment.build("il", "2")
    obj = json.loads(simapp(sim_dir, "--json", *ROOM_RUN))
    assert CORE_KEYS <= set(obj) and ROOM_KEYS <= set(obj["room"])
    assert all(MOTE_KEYS <= set(m) for m in obj["per_mote"]) and len(obj["per_mote"]) == 6
    assert [m["mote"] for m in obj["room"]["motes"]] == [1, 2, 3, 4, 5]
    assert [w["window"] for w in obj["room"]["windows"]] == [0, 1, 2]
    assert [s["iteration"] for s in obj["room"]["snapshots"]] == [0, 150]
    check_agree(simapp(sim_dir, *ROOM_RUN), obj)
    assert simrun.batch(sim_dir, **{k.lstrip("-").replace("-", "_"): v for k, v in
                                    zip(ROOM_RUN[:-1:2], ROOM_RUN[1::2])})["trace_hash"] == obj["trace_hash"]


def test_nan_is_null_and_per_mote_is_always_there(sim_app):
    sim_dir = sim_app("tests/RadioCounter")
    obj = json.loads(simapp(sim_dir, "--json", "--motes", "3", "--seconds", "10"))
    assert "room" not in obj and len(obj["per_mote"]) == 3
    assert obj["energy_joules_total"] is None and obj["cpu_charges"] is None
    assert all(m["cpu_j"] is None and m["energy_j"] is None and m["radio_j"] > 0 for m in obj["per_mote"])
    check_agree(simapp(sim_dir, "--motes", "3", "--seconds", "10", "--per-mote"), obj)
    assert simrun.figure(obj["energy_joules_total"]) is None and simrun.figure(math.nan) is None


def test_strings_are_escaped(tmp_path):
    odd = 'Setting "two" \\ and / \'three\''
    conf = tmp_path / "odd.conf"
    with open(SETTING2) as f:
        conf.write_text(f.read().replace("name = Setting 2", "name = " + odd))
    obj = json.loads(simapp(experiment.build("il", "2"), "--json", "--setting", str(conf), "--iterations", "5"))
    assert obj["room"]["setting"] == odd


def test_arrays_of_more_than_256_items_stay_json(sim_app):
    """A counter of items once wrapped at 256 and dropped a comma: a light-grid
    run of 60,000 iterations has 600 windows of 100."""
    sim_dir = sim_app("tests/RadioCounter")
    obj = json.loads(simapp(sim_dir, "--json", "--motes", "300", "--seconds", "1"))
    assert [m["mote"] for m in obj["per_mote"]] == list(range(300))
