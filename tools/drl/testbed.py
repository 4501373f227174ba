"""The light-grid testbed: a room node (apps/RoomNode, node 0) and the motes
of a setting (apps/LightGrid), on the simulated Mica2 chip (mica2-net) or in
the packet simulator (make sim ROOM=node, where node 0 runs the room node's
code), and the decoding of both images' serial reports.

A room node reports every iteration (room_iteration), and every
ROOM_REPORT_EVERY iterations and at the end its own traffic (room_status)
and each mote's tallies (room_mote); an image on the wrong node reports a
lightgrid_error. Decoders come from the headers through nescc-mig."""

import functools
import os
import subprocess
import tempfile

from . import chip, dump, experiment, messages, paths, simrun

ROOM_APP = os.path.join(paths.ROOT, "apps", "RoomNode")
ROOM_HEADER = os.path.join(ROOM_APP, "RoomNode.h")
ERROR_CODES = {1: "not a mote of the setting", 2: "room node image not on node 0",
               3: "the room plays another setting", 4: "no room heard"}


class TestbedError(RuntimeError):
    pass


@functools.lru_cache(maxsize=None)
def room_classes():
    inc = [experiment.APP_DIR]
    return {name: messages.load(ROOM_HEADER, name, inc)
            for name in ("room_iteration", "room_mote", "room_status")}


@functools.lru_cache(maxsize=None)
def error_class():
    return messages.load(experiment.HEADER, "lightgrid_error", [experiment.APP_DIR])


def _decode_all(data):
    """{struct name: [decoded dicts]} for every known report in a stream,
    and the number of corrupt frames."""
    classes = dict(room_classes())
    status_cls, traffic_cls = experiment.message_classes()
    classes.update(lightgrid_status=status_cls, lightgrid_traffic=traffic_cls,
                   lightgrid_error=error_class())
    by_type = {cls.get_amType(): (name, cls) for name, cls in classes.items()}
    records, stats = dump.decode_stream(data)
    out = {name: [] for name in classes}
    for r in records:
        if r["am_type"] in by_type and "payload" in r:
            name, cls = by_type[r["am_type"]]
            out[name].append(messages.decode(cls, bytes.fromhex(r["payload"])))
    return out, dump.corrupt_count(stats)


def room_reports(data):
    """The room node's serial stream: {"iterations": [...], "status": last
    room_status, "motes": {mote: last room_mote}, "errors": [...], "corrupt": n}."""
    d, corrupt = _decode_all(data)
    motes = {}
    for m in d["room_mote"]:
        motes[m["mote"]] = m
    return {"iterations": d["room_iteration"], "status": d["room_status"][-1] if d["room_status"] else None,
            "motes": motes, "errors": d["lightgrid_error"], "corrupt": corrupt}


def mote_reports(data):
    """A LightGrid mote's serial stream: its status reports, the last
    traffic report of each learner kind and of each room kind, its errors."""
    d, corrupt = _decode_all(data)
    traffic, room = {}, {}
    for t in d["lightgrid_traffic"]:
        if t["kind"] >= experiment.ROOM_KIND:
            room[experiment.ROOM_KINDS[t["kind"] - experiment.ROOM_KIND]] = t
        else:
            traffic[t["kind"]] = t
    return {"status": d["lightgrid_status"], "final": d["lightgrid_status"][-1] if d["lightgrid_status"] else None,
            "traffic": traffic, "room_traffic": room, "errors": d["lightgrid_error"], "corrupt": corrupt}


def variables(learner, setting, iterations, seed=1, environment="deterministic", rho=0.2, defines=""):
    v = {"DRL": learner, "SETTING": str(setting), "ITERATIONS": int(iterations), "SEED": int(seed),
         "ENVIRONMENT": environment, "RHO": rho}
    if defines:
        v["DEFINES"] = defines
    return v


def _make_mica2(app_dir, words):
    done = subprocess.run(["make", "-s", "mica2"] + words, cwd=app_dir, capture_output=True, text=True)
    if done.returncode != 0:
        raise TestbedError("make mica2 %s in %s failed:\n%s" % (" ".join(words), app_dir, done.stderr.strip()))
    for line in done.stdout.splitlines():
        if line.strip().startswith("compiled ") and " to " in line:
            return os.path.join(app_dir, line.split(" to ", 1)[1].strip())
    raise TestbedError("make mica2 in %s did not say where it compiled to:\n%s" % (app_dir, done.stdout))


def build_mica2(learner, setting, iterations, **kw):
    """(room node image, mote image) for the Mica2."""
    v = variables(learner, setting, iterations, **kw)
    room_words = ["%s=%s" % kv for kv in sorted(v.items())]
    mote_words = ["%s=%s" % kv for kv in sorted(v.items()) if kv[0] in ("DRL", "SETTING", "DEFINES")]
    return (_make_mica2(ROOM_APP, room_words), _make_mica2(experiment.APP_DIR, mote_words))


def build_sim(learner, setting, iterations, **kw):
    """The packet simulator's build whose node 0 is the room node."""
    v = variables(learner, setting, iterations, **kw)
    v["ROOM"] = "node"
    return simrun.build("LightGrid", v)


def _collect(serial_dir, motes):
    out = {}
    with open(os.path.join(serial_dir, "mote-0.bin"), "rb") as f:
        out["room"] = room_reports(f.read())
    out["motes"] = {}
    for m in range(1, motes + 1):
        with open(os.path.join(serial_dir, "mote-%d.bin" % m), "rb") as f:
            out["motes"][m] = mote_reports(f.read())
    return out


def run_chip(room_image, mote_image, motes, seconds, seed=1, boot_spread=0.05, profile=None, **kw):
    """The testbed on mica2-net: the harness's report under "chip", the
    decoded serial reports under "room" and "motes"."""
    with tempfile.TemporaryDirectory() as tmp:
        report = chip.run(["0=%s" % room_image, "1-%d=%s" % (motes, mote_image)], seconds, seed=seed,
                          serial_dir=tmp, boot_spread=boot_spread, profile=profile, **kw)
        out = _collect(tmp, motes)
    out["chip"] = report
    return out


def run_sim(sim_dir, motes, seconds, seed=1, boot_spread=0.05, channel="ideal"):
    """The testbed in the packet simulator: its results under "sim"."""
    with tempfile.TemporaryDirectory() as tmp:
        res = simrun.batch(sim_dir, motes=motes + 1, seconds=seconds, seed=seed, boot_spread=boot_spread,
                           channel=channel, serial_dir=tmp, per_mote=True)
        out = _collect(tmp, motes)
    out["sim"] = res
    return out
