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

from . import chip, dump, experiment, learners, messages, paths, simrun

ROOM_APP = os.path.join(paths.ROOT, "apps", "RoomNode")
ROOM_HEADER = os.path.join(ROOM_APP, "RoomNode.h")
ERROR_CODES = {1: "not a mote of the setting", 2: "room node image not on node 0",
               3: "the room plays another setting", 4: "no room heard",
               5: "a checkpoint could not be saved"}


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


# room_iteration flags (apps/RoomNode/RoomNode.h)
EVALUATION, EVALUATION_OPTIMAL = 8, 16


def room_reports(data):
    """The room node's serial stream: {"iterations": [training iterations],
    "evaluations": [the last step of each evaluation phase, with
    "trained" (the training iterations before it) and "optimal"], "status":
    last room_status, "motes": {mote: last room_mote}, "errors": [...],
    "corrupt": n}."""
    d, corrupt = _decode_all(data)
    motes = {}
    for m in d["room_mote"]:
        motes[m["mote"]] = m
    training = [r for r in d["room_iteration"] if not r["flags"] & EVALUATION]
    phases = {}
    for r in d["room_iteration"]:
        if r["flags"] & EVALUATION:      # numbered (step << 24) | trained: a phase's last step comes last
            phases[r["iteration"] & 0xFFFFFF] = dict(r, trained=r["iteration"] & 0xFFFFFF,
                                                     step=r["iteration"] >> 24,
                                                     optimal=bool(r["flags"] & EVALUATION_OPTIMAL))
    return {"iterations": training, "evaluations": [phases[t] for t in sorted(phases)],
            "status": d["room_status"][-1] if d["room_status"] else None,
            "motes": motes, "errors": d["lightgrid_error"], "corrupt": corrupt}


def mote_reports(data):
    """A LightGrid mote's serial stream: its status reports, the last
    traffic report of each learner kind and of each room kind, training's
    and apart evaluation phases' (empty without phases), its errors."""
    d, corrupt = _decode_all(data)
    traffic, room = experiment.last_traffic_by_kind(d["lightgrid_traffic"])
    phase, phase_room = experiment.last_traffic_by_kind(d["lightgrid_traffic"], evaluation=True)
    return {"status": d["lightgrid_status"], "final": d["lightgrid_status"][-1] if d["lightgrid_status"] else None,
            "traffic": traffic, "room_traffic": room, "evaluation_traffic": phase,
            "evaluation_room_traffic": phase_room, "errors": d["lightgrid_error"], "corrupt": corrupt}


def variables(learner, setting, iterations, seed=1, environment="deterministic", rho=0.2, defines="",
              auth=True, key="", checkpoint=None, evaluate_every=0, evaluate_steps=5):
    v = {"DRL": learner, "SETTING": str(setting), "ITERATIONS": int(iterations), "SEED": int(seed),
         "ENVIRONMENT": environment, "RHO": rho}
    if evaluate_every:
        v.update(EVALUATE_EVERY=int(evaluate_every), EVALUATE_STEPS=int(evaluate_steps))
    if checkpoint is not None:
        v["CHECKPOINT"] = int(checkpoint)
    if defines:
        v["DEFINES"] = defines
    if not auth:
        v["AUTH"] = "0"
    if key:
        v["KEY"] = key
    return v


def make_mica2(app_dir, words):
    """`make mica2` in app_dir with make variables `words` (["DRL=il", ...]):
    the image's main.exe."""
    with paths.build_lock():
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
    mote_words = ["%s=%s" % kv for kv in sorted(v.items()) if kv[0] in ("DRL", "SETTING", "DEFINES", "AUTH", "KEY", "CHECKPOINT")]
    return (make_mica2(ROOM_APP, room_words), make_mica2(experiment.APP_DIR, mote_words))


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


def run_sim(sim_dir, motes, seconds, seed=1, boot_spread=0.05, channel="ideal", charges=None):
    """The testbed in the packet simulator: its results under "sim"."""
    with tempfile.TemporaryDirectory() as tmp:
        res = simrun.batch(sim_dir, motes=motes + 1, seconds=seconds, seed=seed, boot_spread=boot_spread,
                           channel=channel, serial_dir=tmp, per_mote=True, charges=charges)
        out = _collect(tmp, motes)
    out["sim"] = res
    return out


def period_ms(learner, setting, auth=True, image=None):
    """LIGHTGRID_PERIOD_MS of a Mica2 testbed build (binary ms), as the
    preprocessor works it out from LightGridPeriod.h and the learner's
    LearnerConfig.h (authenticated radios need a longer period): the build
    of the mote image `image` (its main.exe) when given, else the plain
    build of learner, setting and auth."""
    if image:
        gen = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(image))), "gen")
    else:
        gen = os.path.join(experiment.APP_DIR, "build", "%s-%s-node%s" % (
            learner, experiment.setting_label(str(setting)), "" if auth else "-noauth"), "gen")
    if not os.path.isdir(gen):
        raise TestbedError("no generated headers in %s: build the mote image first" % gen)
    inc = [os.path.join(paths.ROOT, "lib", "drl", learner), os.path.join(paths.ROOT, "lib", "drl"),
           os.path.join(paths.ROOT, "lib", "drl", "ve"), os.path.join(paths.ROOT, "lib", "lightgrid"),
           experiment.APP_DIR, gen]
    cmd = ["avr-gcc", "-mmcu=atmega128", "-E", "-P", "-x", "c", "-DLIGHTGRID_RADIO_ROOM"] + \
        (["-DAM_AUTH"] if auth else []) + ["-include", "LightGridPeriod.h"] + ["-I" + d for d in inc] + ["-"]
    done = subprocess.run(cmd, input="lightgrid_period = LIGHTGRID_PERIOD_MS;\n", capture_output=True, text=True)
    line = [l for l in done.stdout.splitlines() if l.startswith("lightgrid_period =")]
    if done.returncode != 0 or not line:
        raise TestbedError("cannot work out LIGHTGRID_PERIOD_MS for %s on setting %s: %s"
                           % (learner, setting, done.stderr.strip()))
    expr = line[0].split("=", 1)[1].rstrip(";").replace("UL", "").replace("U", "")
    if not all(c in "0123456789+-*/() " for c in expr):
        raise TestbedError("LIGHTGRID_PERIOD_MS is not a plain expression: %s" % expr)
    return int(eval(expr))


def measure(learner, setting, iterations=120, seed=1, skip=4):
    """One learner's figures on a simulated six-mote testbed: sizes, stack,
    CPU cycles per iteration by class of code (median and max over every
    mote's iterations), radio bytes per iteration, duty cycle, and the
    longest start-to-learnt span any mote measured (the period the learner
    needs, room phase included)."""
    import numpy as np
    room_image, mote_image = build_mica2(learner, setting, iterations, seed=seed)
    period = period_ms(learner, setting, image=mote_image)
    seconds = 1.0 + period / 1024.0 * (iterations + 4)
    run = run_chip(room_image, mote_image, 5, seconds, seed=seed,
                   profile={m: chip.DEFAULT_CLASSES for m in range(1, 6)})
    motes = [m for m in run["chip"]["per_mote"] if m["id"] != 0]
    per_it = [chip.iterations(m["profile"], period, skip=skip) for m in motes]
    names = per_it[0]["classes"]
    cycles = np.concatenate([p["cycles"] for p in per_it])

    def col(name):
        return cycles[:, names.index(name)]
    finals = [r["final"] for r in run["motes"].values()]
    learnt = min(f["iteration"] for f in finals)
    rom, ram = chip.image_sizes(mote_image)
    room_rom, room_ram = chip.image_sizes(room_image)
    return {
        "rom_bytes": rom, "ram_bytes": ram, "room_rom_bytes": room_rom, "room_ram_bytes": room_ram,
        "stack_max_bytes": max(m["stack_max_bytes"] for m in motes),
        "stack_static_bytes": _stack_bound(mote_image),
        "room_stack_max_bytes": max(m["stack_max_bytes"] for m in run["chip"]["per_mote"] if m["id"] == 0),
        "room_stack_static_bytes": _stack_bound(room_image),
        "learner_cycles_median": float(np.median(col("learner"))),
        "learner_cycles_max": int(col("learner").max()),
        "radio_cycles_median": float(np.median(col("radio"))),
        "radio_cycles_max": int(col("radio").max()),
        "auth_cycles_median": float(np.median(col("auth"))),
        "active_cycles_median": float(np.median(cycles.sum(axis=1))),
        "radio_tx_bytes_per_iteration": sum(m["tx_bytes"] for m in motes) / len(motes) / max(learnt, 1),
        "cpu_duty_cycle": float(np.mean([m["cpu_active_cycles"] / m["cycles"] for m in motes])),
        "period_ms": period,
        "span_max_ms": max(f["span_max_ms"] for f in finals),
        "iterations_measured": int(len(cycles)),
        "iterations_learnt_min": learnt,
        "lost": sum(f["lost"] for f in finals),
        "missing": sum(t["missing"] for t in run["room"]["motes"].values()),
    }


def _stack_bound(image):
    """The image's static stack bound (tools/drl/stack.py), -1 when unknown."""
    from . import stack
    bound = stack.analyse(image)["stack_bytes"]
    return -1 if bound is None else bound


LEARNERS = tuple(learners.on_mica2())


def bench(learners=LEARNERS, settings=(2, 4), iterations=120, out=print):
    """`name: value` lines of measure() for every learner that fits a Mica2."""
    for setting in settings:
        for learner in learners:
            f = measure(learner, setting, iterations)
            for key, value in f.items():
                fmt = "%.4f" if isinstance(value, float) and key == "cpu_duty_cycle" else \
                      "%.1f" if isinstance(value, float) else "%d"
                out(("mica2_%s_setting%s_%s: " + fmt) % (learner, setting, key, value))
    out("figures: six Mica2 chips on mica2-net (room node + 5 motes), %d iterations of each setting, "
        "deterministic room; cycles per iteration by source (lib/drl = learner, chips/cc1000 and "
        "AM layers = radio), medians and maxima over every mote's iterations after the first 4" % iterations)
    from . import stack
    stack.bench(out=out)
