"""Light-grid experiments in the simulator: one run is (algorithm, setting,
environment, rho, iterations, seed, channel); its result is a JSON file, and
a set of runs has a summary.

A run builds apps/LightGrid with DRL=<algorithm> SETTING=<setting>, lets the
simulator's room plug-in play the environment (lib/lightgrid/sim), and reads
each mote's counters back from what it wrote to its serial port, decoded
through nescc-mig from apps/LightGrid/LightGrid.h. Result files hold no wall
times, so the same run gives the same file, byte for byte.

Results that cannot lie: a result file records `build_hash`, a hash of what
the firmware was built from (build_hash: every source the build can read,
its flags, its generated headers, the setting file's text, the simulator
core and the make rules; with energy, the handler table too), and
`params_hash`, a hash of the parameters. A result is reused only when both
are those of the run asked for (read_result), so editing a learner or a
setting file reruns exactly the runs it affects. The simapp of each hash is
kept under build/lightgrid-builds/HASH/: what ran is what the hash says,
whatever rebuilds the build directory afterwards."""

import functools
import hashlib
import json
import os
import re
import statistics
import tempfile

from tinyos import serial

from . import dump, handlers, learners, messages, paths, room, simrun

APP = "LightGrid"
APP_DIR = os.path.join(paths.ROOT, "apps", APP)
HEADER = os.path.join(APP_DIR, "LightGrid.h")
SETTINGS_DIR = room.SETTINGS_DIR
ENVIRONMENTS = ("deterministic", "partial", "full")
CHANNELS = ("ideal", "radio")
WINDOW = 1000          # iterations per point of the reward and convergence curves
TRAFFIC_FIELDS = ("sent", "received", "missed", "late", "duplicate", "bytes_sent", "bytes_received", "failed")
BOOT_SPREAD = 0.05     # seconds: the motes start within one iteration of each other


class ExperimentError(RuntimeError):
    pass


def algorithms():
    return learners.names()


def setting_file(setting):
    """A setting number (1-4) or the path of a setting file."""
    text = str(setting)
    path = os.path.abspath(room.setting_path(text))
    if not os.path.isfile(path):
        known = sorted(f[len("setting"):-len(".conf")] for f in os.listdir(SETTINGS_DIR)
                       if f.startswith("setting") and f.endswith(".conf"))
        raise ExperimentError("no setting '%s' (give a number, one of %s, or a setting file)"
                              % (text, ", ".join(known)))
    return path


def setting_label(setting):
    text = str(setting)
    return "setting%s" % text if text.isdigit() else os.path.splitext(os.path.basename(text))[0]


def _short_hash(data, n=8):
    return hashlib.sha256(data if isinstance(data, bytes) else data.encode()).hexdigest()[:n]


def setting_tag(setting):
    """What names a setting in result file names: setting<N> for a number;
    for a file, its base name and a short hash of its absolute path, so
    two files of one name in different directories never share results."""
    text = str(setting)
    if text.isdigit():
        return "setting" + text
    return "%s-%s" % (setting_label(text), _short_hash(os.path.abspath(text)))


def make_setting(path):
    """The setting file make builds from. The Makefile names a build
    directory after the setting file's base name, so two files of one name
    would share a build (and its generated constants): a file outside lib/
    is built from a copy under build/settings/ named with a hash of its
    text, so that a build directory holds one text's build (and the same
    text, from anywhere, finds its build made)."""
    if path.startswith(os.path.join(paths.ROOT, "lib") + os.sep):
        return path
    with open(path, "rb") as f:
        data = f.read()
    base, ext = os.path.splitext(os.path.basename(path))
    copy = os.path.join(paths.BUILD, "settings", "%s-%s%s" % (base, _short_hash(data), ext))
    if not os.path.isfile(copy):
        os.makedirs(os.path.dirname(copy), exist_ok=True)
        paths.write_atomic(copy, data)
    return copy


def _make(fn, path, *args):
    """fn(*args) with make's messages naming the setting file as given, not its copy."""
    made = make_setting(path)
    try:
        return fn(made, *args)
    except simrun.RunError as e:
        if made == path:
            raise
        raise simrun.RunError(str(e).replace(made, path).replace(os.path.basename(made), os.path.basename(path)))


_builds = {}


def make_variables(algorithm, path, defines="", auth=True):
    """The make variables of a LightGrid build: learner, setting file, extra
    -D flags, and AUTH=0 for radios that do not authenticate."""
    variables = {"DRL": algorithm, "SETTING": path}
    if defines:
        variables["DEFINES"] = defines
    if not auth:
        variables["AUTH"] = "0"
    return variables


def build(algorithm, setting, defines="", auth=True):
    """The simulator build of LightGrid for this learner and setting, with
    extra -D flags (built once per process)."""
    if algorithm not in algorithms():
        raise ExperimentError("no algorithm '%s' (known: %s)" % (algorithm, ", ".join(algorithms())))
    path = setting_file(setting)
    key = (algorithm, path, defines, auth)
    if key not in _builds:
        with paths.build_lock():
            _builds[key] = _make(lambda made: simrun.build(APP, make_variables(algorithm, made, defines, auth)), path)
    return _builds[key]


_charges = {}


def cpu_charges(algorithm, setting, defines="", auth=True):
    """(charge table path, None) for this learner and setting's simulator
    build, from the Mica2 mote image's handler table (make mica2 handlers,
    measured once per image); (None, why) when there can be no table: the
    learner or the setting does not run on a Mica2."""
    path = setting_file(setting)
    key = (algorithm, path, defines, auth)
    if key not in _charges:
        if not learners.get(algorithm).mica2:
            _charges[key] = (None, "the %s learner does not run on a Mica2 (DRL_MICA2 0 in its LearnerConfig.h)"
                             % algorithm)
        elif path.endswith(".game"):
            _charges[key] = (None, "matrix games are played by the simulator's room only")
        else:
            with paths.build_lock():
                image_dir = _make(lambda made: simrun.handler_table(APP, make_variables(algorithm, made, defines,
                                                                                        auth)), path)
            sim_dir = build(algorithm, setting, defines, auth)
            try:
                _charges[key] = (handlers.charge_file(image_dir, sim_dir), None)
            except handlers.HandlerError as e:
                raise ExperimentError(str(e))
    return _charges[key]


# --- what a result was made from -------------------------------------------------
# The files a simulator build of LightGrid can read: make's own list (SIM_SOURCES
# in support/make/sim.rules: every .nc, .h and .c under these directories, build
# directories left out) less the other learners' directories, which a build's
# include path does not hold; and the make rules themselves.
SOURCE_ROOTS = ("tos", "tossim/core", "tossim/platform", "tossim/batch", "lib", "apps/LightGrid")
SOURCE_EXTS = (".nc", ".h", ".c")
MAKE_RULES = ("support/make",)
BUILD_STORE = os.path.join(paths.BUILD, "lightgrid-builds")

_digests = {}


def file_digest(path):
    """The sha256 of a file's bytes, read again only when its size, inode or
    modification time (ns) changed."""
    st = os.stat(path)
    key = (st.st_mtime_ns, st.st_size, st.st_ino)
    hit = _digests.get(path)
    if hit is None or hit[0] != key:
        with open(path, "rb") as f:
            hit = _digests[path] = (key, hashlib.sha256(f.read()).hexdigest())
    return hit[1]


def build_inputs(algorithm):
    """The tree's files (paths relative to the top, sorted) that a simulator
    build of this learner can read."""
    others = set(algorithms()) - {algorithm}
    drl = os.path.join("lib", "drl")
    out = []
    for root in SOURCE_ROOTS:
        for d, dirs, files in os.walk(os.path.join(paths.ROOT, root)):
            rel = os.path.relpath(d, paths.ROOT)
            dirs[:] = [x for x in dirs if x != "build" and not (rel == drl and x in others)]
            out += [os.path.join(rel, f) for f in files if f.endswith(SOURCE_EXTS)]
    for root in MAKE_RULES:
        out += [os.path.join(root, f) for f in os.listdir(os.path.join(paths.ROOT, root))
                if os.path.isfile(os.path.join(paths.ROOT, root, f))]
    out += ["apps/LightGrid/Makefile", "apps/LightGrid/LightGrid.mk"]
    return sorted(out)


LINE_MARK = re.compile(r'^# \d+ "([^"]+)"', re.M)
INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]+"([^"]+)"', re.M)


def search_dirs(algorithm, sim_dir):
    """Where the build's #include "..." finds files (its -I directories)."""
    rels = [os.path.join("lib", "drl", algorithm), "lib/drl", "lib/drl/ve", "lib/lightgrid/sim", "lib/lightgrid",
            "lib/games", "lib/auth", "apps/LightGrid", "tos/lib/auth", "tos/lib/checkpoint", "tossim/core",
            "tossim/platform", "tos/types", "tos/system", "tos/interfaces"]
    return [os.path.join(os.path.dirname(sim_dir), "gen")] + [os.path.join(paths.ROOT, r) for r in rels]


def read_files(algorithm, sim_dir, seeds=()):
    """The tree's files (relative paths) the build in sim_dir read, as far
    as can be told: those its generated C (app.c) names, and `seeds`, closed
    over #include "..." (the including file's directory first, then
    search_dirs). Reaches what a directory list misses, such as the Mica2
    headers the simulator core includes from platforms/."""
    app_c = os.path.join(sim_dir, "app.c")
    todo = []
    if os.path.isfile(app_c):
        with open(app_c, errors="replace") as f:
            for name in set(LINE_MARK.findall(f.read())):
                todo.append(os.path.normpath(os.path.join(APP_DIR, name)))
    todo += [os.path.join(paths.ROOT, r) for r in seeds]
    dirs = search_dirs(algorithm, sim_dir)
    seen = set()
    while todo:
        path = todo.pop()
        if path in seen or not os.path.isfile(path):
            continue
        seen.add(path)
        with open(path, errors="replace") as f:
            for inc in INCLUDE.findall(f.read()):
                for d in [os.path.dirname(path)] + dirs:
                    found = os.path.normpath(os.path.join(d, inc))
                    if os.path.isfile(found):
                        todo.append(found)
                        break
    top = paths.ROOT + os.sep
    return sorted(os.path.relpath(p, paths.ROOT) for p in seen
                  if p.startswith(top) and os.sep + "build" + os.sep not in p[len(top) - 1:])


def build_hash(algorithm, sim_dir, setting_path, charges=None):
    """16 hex digits of sha256 over what the build in sim_dir was made from:
    each input's path and content (build_inputs, and what read_files finds
    the build read beyond them), the build's flags file and its generated
    headers (the setting's constants, the VE plan), the checkout's path
    taken out of both so that two clones agree, the setting file's text
    (the room reads it at run time too), and the handler table's when the
    CPU is charged from one."""
    h = hashlib.sha256()
    inputs = build_inputs(algorithm)
    for rel in sorted(set(inputs) | set(read_files(algorithm, sim_dir, inputs))):
        h.update(("%s %s\n" % (rel, file_digest(os.path.join(paths.ROOT, rel)))).encode())
    with open(os.path.join(sim_dir, "flags")) as f:
        h.update(("flags %s\n" % f.read().replace(paths.ROOT, ".")).encode())
    gen = os.path.join(os.path.dirname(sim_dir), "gen")
    for name in sorted(os.listdir(gen)) if os.path.isdir(gen) else ():
        if not name.endswith(".tmp"):
            # Generated headers name their setting file's path in a comment.
            with open(os.path.join(gen, name), "rb") as f:
                text = f.read().replace(paths.ROOT.encode(), b".")
            h.update(("gen/%s %s\n" % (name, hashlib.sha256(text).hexdigest())).encode())
    h.update(("setting %s\n" % file_digest(setting_path)).encode())
    if charges:
        h.update(("charges %s\n" % file_digest(charges)).encode())
    return h.hexdigest()[:16]


def params_hash(p):
    """16 hex digits of sha256 over a run's parameters (canonical JSON)."""
    return _short_hash(json.dumps(p, sort_keys=True), 16)


def install_executable(data, dest):
    """dest holds the executable bytes `data`, written aside and moved in
    with its mode already set: a process that sees it can run it."""
    os.makedirs(os.path.dirname(dest), exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(dest), prefix=".simapp.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            os.fchmod(f.fileno(), 0o755)
        os.replace(tmp, dest)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


_prepared = {}


def config_of(p):
    """What of a run's parameters chooses its build."""
    return (p["algorithm"], str(p["setting"]), p.get("defines") or "", bool(p.get("auth", True)),
            bool(p.get("energy")))


def prepare(algorithm, setting, defines="", auth=True, energy=False, fresh=True):
    """A configuration's build, ready for runs: made (make sim; with energy,
    make mica2 handlers too), hashed (build_hash), and its simapp kept as
    BUILD_STORE/HASH/simapp. A dict: hash, simapp, charges (the handler
    table or None), cpu_energy (what result files say of the CPU's energy),
    setting_file. With fresh (what a sweep does, once per configuration)
    make runs again, which costs 0.15 s when the build is up to date;
    without, a process's earlier answer is reused."""
    if algorithm not in algorithms():
        raise ExperimentError("no algorithm '%s' (known: %s)" % (algorithm, ", ".join(algorithms())))
    path = setting_file(setting)
    key = (algorithm, path, defines or "", bool(auth), bool(energy))
    if fresh or key not in _prepared:
        with paths.build_lock():
            _builds.pop(key[:4], None)
            _charges.pop(key[:4], None)
            sim_dir = build(algorithm, setting, defines, auth)
            charges, why = cpu_charges(algorithm, setting, defines, auth) if energy else (None, "not asked for")
            digest = build_hash(algorithm, sim_dir, path, charges)
            simapp = os.path.join(BUILD_STORE, digest, "simapp")
            if not os.path.isfile(simapp):
                with open(os.path.join(sim_dir, "simapp"), "rb") as f:
                    install_executable(f.read(), simapp)
        _prepared[key] = {
            "hash": digest, "simapp": simapp, "charges": charges, "setting_file": path,
            "cpu_energy": ("charged per handler run from %s" % os.path.relpath(charges, paths.ROOT)) if charges
            else "unknown: %s" % why,
        }
    return _prepared[key]


@functools.lru_cache(maxsize=None)
def message_classes():
    """The decoders of the serial reports (loaded once per process)."""
    return (messages.load(HEADER, "lightgrid_status", [APP_DIR]),
            messages.load(HEADER, "lightgrid_traffic", [APP_DIR]))


# lightgrid_traffic kinds from LIGHTGRID_ROOM_KIND on count the mote's traffic
# with the room (RoomProtocol.h's ROOM_KIND_*), not the learner's; those with
# LIGHTGRID_EVALUATION_KIND count evaluation phases' traffic (LightGrid.h).
ROOM_KIND = 0x80
EVALUATION_KIND = 0x40
ROOM_KINDS = ("beacon", "act", "outcome")


def last_traffic_by_kind(traffic, evaluation=False):
    """The last lightgrid_traffic report of each kind of training's counts
    (of evaluation phases' with evaluation=True): ({learner kind: report},
    {room kind name: report}), kinds without the evaluation flag."""
    learner, room = {}, {}
    for t in traffic:
        if bool(t["kind"] & EVALUATION_KIND) != evaluation:
            continue
        kind = t["kind"] & ~EVALUATION_KIND
        if kind >= ROOM_KIND:
            room[ROOM_KINDS[kind - ROOM_KIND]] = dict(t, kind=kind)
        else:
            learner[kind] = dict(t, kind=kind)
    return learner, room


def serial_reports(data, status_cls, traffic_cls):
    """What a run's result takes from one mote's serial stream: (the number
    of status reports, the last one's fields or None, the last
    lightgrid_traffic report of each kind byte as dicts in the order the
    kinds first appear, the corrupt frames counted). A simulated stream
    should have no corrupt frame; a report whose payload is not its
    struct's size is counted as one. This runs once a mote a run, over
    thousands of reports: each report is one struct unpack, and only the
    reports kept become dicts (last_traffic_by_kind gives the same answer
    from these as from every report)."""
    frames, stats = serial.decode_frames(data)
    status_type, traffic_type = status_cls.get_amType(), traffic_cls.get_amType()
    status_size, traffic_size = status_cls().data_length, traffic_cls().data_length
    traffic_names = messages.fields(traffic_cls)
    unpack_traffic = messages.decoder(traffic_cls).unpack
    kind_at = traffic_names.index("kind")
    reports, last_status, last_traffic = 0, None, {}
    for f in frames:
        if f.protocol == serial.PROTO_ACK:
            continue
        if not serial.holds_am_packet(f):
            stats.too_short += 1
            continue
        d = f.data
        am_type, size = d[6], len(d) - serial.AM_HEADER_LEN
        if am_type == status_type:
            if size != status_size:
                stats.too_short += 1
                continue
            reports += 1
            last_status = d
        elif am_type == traffic_type:
            if size != traffic_size:
                stats.too_short += 1
                continue
            values = unpack_traffic(d[serial.AM_HEADER_LEN:])
            last_traffic[values[kind_at]] = values
    final = None
    if last_status is not None:
        decoded = messages.decoder(status_cls)(last_status[serial.AM_HEADER_LEN:])
        final = {k: decoded[k] for k in messages.fields(status_cls)}
    traffic = [dict(zip(traffic_names, v)) for v in last_traffic.values()]
    return reports, final, traffic, dump.corrupt_count(stats)


# The spec's evaluation phases (Metrics): every 500 iterations and after the
# last, 5 iterations of greedy play; 0 turns them off (the online criterion).
EVALUATE_EVERY = 500
EVALUATE_STEPS = 5


def phases_label(every, steps):
    """How names mark the evaluation phases: nothing for the default ones,
    "online" for none (the online criterion), "evalExK" for others."""
    if not every:
        return "online"
    return "" if (every, steps) == (EVALUATE_EVERY, EVALUATE_STEPS) else "eval%dx%d" % (every, steps)


def case_name(p):
    """What names a case: everything of the parameters but the seed (a
    setting file by its base name and a hash of its path: setting_tag)."""
    rho = "" if p["environment"] == "deterministic" else "-rho%g" % p["rho"]
    loss = "-loss%g" % p["loss"] if p.get("loss") else ""
    auth = "" if p.get("auth", True) else "-noauth"
    adversary = "-adv-" + re.sub(r"[:,+]", "-", p["adversary"]).replace("=", "") if p.get("adversary") else ""
    reboot = "-reboot-" + re.sub(r"[:,]", "-", p["reboot"]) if p.get("reboot") else ""
    defines = "".join("-" + d[2:] for d in p["defines"].split()) if p.get("defines") else ""
    phases = phases_label(p.get("evaluate_every") or 0, p.get("evaluate_steps"))
    phases = "-" + phases if phases else ""
    return "%s-%s-%s%s-%s%s%s%s%s%s%s" % (p["algorithm"], setting_tag(p["setting"]), p["environment"], rho,
                                          p["channel"], loss, auth, adversary, reboot, defines, phases)


def run_name(p):
    return "%s-seed%d" % (case_name(p), p["seed"])


def params(algorithm, setting, environment="deterministic", rho=0.2, iterations=60000, seed=1,
           channel="ideal", loss=0.0, energy=False, auth=True, adversary=None, reboot=None, defines=None,
           evaluate_every=EVALUATE_EVERY, evaluate_steps=EVALUATE_STEPS):
    """A run's parameters. With energy, the CPU's energy is charged from the
    Mica2 image's handler table (built and measured first if need be);
    without, CPU and total energy are None: unknown, not estimated. With
    auth (the default), the motes' radio authenticates every message. An
    adversary ("forge", "replay" or "jam", with :name=value,... parameters:
    tossim/core/sim_adversary.h) adds a rogue radio to the simulation. A
    reboot ("MOTE:ITERATION,...", checked by parse_reboot) power-cycles those
    motes when the room beacons those iterations (simapp --reboot). Defines
    are -D flags the learner is built with ({NAME: value} or
    "-DNAME=VALUE ..."), kept in one spelling: sorted by name. With
    evaluate_every E > 0 (by default EVALUATE_EVERY), the team plays an evaluation phase of
    evaluate_steps iterations after every E iterations and after the last
    (simapp --evaluate-every), and convergence is read on those; without,
    on the online criterion (and the parameters say nothing of it, so that
    results made before the phases existed keep their hashes)."""
    if environment not in ENVIRONMENTS:
        raise ExperimentError("environment '%s' is not one of %s" % (environment, ", ".join(ENVIRONMENTS)))
    if channel not in CHANNELS:
        raise ExperimentError("channel '%s' is not one of %s" % (channel, ", ".join(CHANNELS)))
    if loss and channel != "radio":
        raise ExperimentError("link loss needs the packet-level radio (--channel radio)")
    if int(evaluate_every) < 0 or not 1 <= int(evaluate_steps) <= 255:
        raise ExperimentError("evaluation phases need every >= 0 iterations and 1 to 255 steps, not %s and %s"
                              % (evaluate_every, evaluate_steps))
    phases = {"evaluate_every": int(evaluate_every), "evaluate_steps": int(evaluate_steps)} if evaluate_every else {}
    return {**phases, "algorithm": algorithm, "setting": str(setting), "environment": environment,
            "rho": float(rho), "iterations": int(iterations), "seed": int(seed), "channel": channel,
            "loss": float(loss), "energy": bool(energy), "auth": bool(auth), "adversary": adversary or None,
            "reboot": reboot or None, "defines": canonical_defines(defines)}


def canonical_defines(defines):
    """-D flags in one spelling, "-DA=1 -DB=2" sorted by name; None for none."""
    if not defines:
        return None
    if isinstance(defines, dict):
        items = defines.items()
    else:
        items = []
        for word in defines.split():
            if not word.startswith("-D"):
                raise ExperimentError("defines '%s': '%s' is not -DNAME=VALUE" % (defines, word))
            name, _, value = word[2:].partition("=")
            items.append((name, value or "1"))
    return " ".join("-D%s=%s" % kv for kv in sorted(items)) or None


def parse_reboot(text, motes, iterations):
    """A --reboot list, MOTE:ITERATION[,...], in its canonical spelling
    ("2:3000,4:100"): each mote one of the setting's (1..motes), each
    iteration below `iterations`, no pair twice. ExperimentError names the
    item that is wrong."""
    items, seen = [], set()
    for item in text.split(","):
        mote, sep, iteration = item.strip().partition(":")
        if not sep or not mote.strip().isdigit() or not iteration.strip().isdigit():
            raise ExperimentError("--reboot %s: '%s' is not MOTE:ITERATION (e.g. 2:3000; several separated by "
                                  "commas)" % (text, item))
        m, i = int(mote), int(iteration)
        if not 1 <= m <= motes:
            raise ExperimentError("--reboot %s: mote %d is not a mote of the setting (1..%d)" % (text, m, motes))
        if i >= iterations:
            raise ExperimentError("--reboot %s: iteration %d is not below --iterations (%d)" % (text, i, iterations))
        if (m, i) in seen:
            raise ExperimentError("--reboot %s: mote %d is rebooted at iteration %d twice" % (text, m, i))
        seen.add((m, i))
        items.append("%d:%d" % (m, i))
    return ",".join(items)


def run(p, snapshots=(), prepared=None):
    """One run: its result as a dict (what a result file holds). Its build
    is `prepared` (prepare's answer for the run's configuration), or the
    one this process prepared for it before (with "decoders", the serial
    reports' classes to use instead of message_classes()'s)."""
    b = prepared or prepare(*config_of(p), fresh=False)
    status_cls, traffic_cls = b.get("decoders") or message_classes()
    with tempfile.TemporaryDirectory() as tmp:
        res = simrun.batch(os.path.dirname(b["simapp"]), charges=b["charges"], setting=b["setting_file"],
                           environment=p["environment"],
                           rho=p["rho"], iterations=p["iterations"], seed=p["seed"],
                           channel=p["channel"], loss=p.get("loss") or None,
                           boot_spread=BOOT_SPREAD, window=WINDOW, adversary=p.get("adversary"),
                           reboot=p.get("reboot"), evaluate_every=p.get("evaluate_every"),
                           evaluate_steps=p.get("evaluate_steps"), serial_dir=tmp, per_mote=True,
                           snapshot=",".join(str(t) for t in snapshots) or None)
        motes = len(res["room"]["motes"])
        streams = {}
        for m in range(1, motes + 1):
            with open(os.path.join(tmp, "mote-%d.bin" % m), "rb") as f:
                streams[m] = f.read()
    out = result_of(p, res, streams, status_cls, traffic_cls)
    out["cpu_energy"] = b["cpu_energy"]
    out["build_hash"] = b["hash"]
    out["params_hash"] = params_hash(p)
    return out


def _add(a, b):
    return None if a is None or b is None else a + b


def result_of(p, res, streams, status_cls, traffic_cls):
    room_res = res["room"]
    setting_name = room_res["setting"]
    sim = simrun.per_mote(res)
    room = {m["mote"]: m for m in room_res["motes"]}
    per_mote, corrupt = [], 0
    energy = {"total": 0.0, "cpu": 0.0, "radio": 0.0, "led": 0.0}
    kinds, evaluation_kinds = {}, {}
    evaluation_acts = 0
    for m in sorted(room):
        status_reports, final, traffic, bad = serial_reports(streams[m], status_cls, traffic_cls)
        corrupt += bad
        s, r = sim[m], room[m]
        for part, key in (("total", "energy_j"), ("cpu", "cpu_j"), ("radio", "radio_j"), ("led", "led_j")):
            energy[part] = _add(energy[part], simrun.figure(s[key]))
        last_traffic, room_traffic = last_traffic_by_kind(traffic)
        phase_traffic, phase_room_traffic = last_traffic_by_kind(traffic, evaluation=True)
        for into, reports in ((kinds, last_traffic), (evaluation_kinds, phase_traffic)):
            for kind, t in reports.items():
                k = into.setdefault(kind, dict({"kind": kind}, **{f: 0 for f in TRAFFIC_FIELDS}))
                for field in TRAFFIC_FIELDS:
                    k[field] += t[field]
        # A room node's acts go out on the simulated radio too (ROOM=node).
        evaluation_acts += phase_room_traffic.get("act", {}).get("sent", 0)
        per_mote.append({
            "mote": m,
            "energy_joules": {"total": simrun.figure(s["energy_j"]), "cpu": simrun.figure(s["cpu_j"]),
                              "radio": simrun.figure(s["radio_j"]), "led": simrun.figure(s["led_j"])},
            "cpu_cycles": simrun.figure(s["cpu_cycles"]),
            "uncharged_task_runs": int(s["uncharged_runs"]),
            "seconds": {"cpu_active": simrun.figure(s["cpu_active_s"]), "cpu_sleep": simrun.figure(s["cpu_sleep_s"]),
                        "radio_tx": float(s["radio_tx_s"]), "radio_rx": float(s["radio_rx_s"]),
                        "radio_off": float(s["radio_off_s"])},
            "radio": {"tx_packets": int(s["tx"]), "tx_bytes": int(s["tx_bytes"]), "rx_packets": int(s["rx"]),
                      "rx_collided": int(s["collided"]), "rx_lost": int(s["lost"]),
                      "rx_missed": int(s["missed"])},
            "room": {"observations": int(r["observations"]), "reward_sum": int(r["reward_sum"]),
                     "level": int(r["level"]), "state": int(r["state"])},
            "reports": status_reports,
            "final_report": final,
            "traffic": [dict((f, t[f]) for f in messages.fields(traffic_cls))
                        for _, t in sorted(last_traffic.items())],
            "room_traffic": {name: {f: t[f] for f in TRAFFIC_FIELDS} for name, t in room_traffic.items()},
        })
        if phase_traffic or phase_room_traffic:
            per_mote[-1]["evaluation_traffic"] = [dict((f, t[f]) for f in messages.fields(traffic_cls))
                                                  for _, t in sorted(phase_traffic.items())]
            per_mote[-1]["evaluation_room_traffic"] = {name: {f: t[f] for f in TRAFFIC_FIELDS}
                                                       for name, t in phase_room_traffic.items()}
    iterations = int(room_res["iterations"])
    tx = sum(m["radio"]["tx_packets"] for m in per_mote)
    # The simulated radio counts every frame; the motes count a phase's
    # apart, and those are taken out of training's (spec, Metrics).
    evaluation_sent = sum(k["sent"] for k in evaluation_kinds.values()) + evaluation_acts
    tx -= evaluation_sent
    online_at = int(room_res["converged_at"])
    evaluations = room_res.get("evaluations")
    converged_at = int(room_res["evaluated_converged_at"]) if evaluations is not None else online_at
    out = dict(p)
    out.update({
        "setting_name": setting_name,
        "iterations_run": iterations,
        # On the evaluated greedy policy when the run had evaluation phases.
        "converged": converged_at >= 0,
        "convergence_iteration": converged_at if converged_at >= 0 else None,
        "online_converged": online_at >= 0,
        "online_convergence_iteration": online_at if online_at >= 0 else None,
        "final_greedy_joint_action": room_res["final_greedy"],
        "greedy_optimal_fraction": float(room_res["greedy_optimal_fraction"]),
        "performed_optimal_fraction": float(room_res["performed_optimal_fraction"]),
        "mean_global_reward": float(room_res["mean_global_reward"]),
        "cells": {"dark": float(room_res["dark_fraction"]), "lit_once": float(room_res["lit_once_fraction"]),
                  "overlit": float(room_res["overlit_fraction"])},
        "lamp_energy": int(room_res["lamp_energy"]),
        "missing_acts": int(room_res["missing_acts"]),
        "messages": {"sent": tx, "per_iteration": tx / iterations if iterations else 0.0,
                     "bytes_sent": sum(k["bytes_sent"] for k in kinds.values()),
                     "bytes_received": sum(k["bytes_received"] for k in kinds.values()),
                     "by_kind": [kinds[k] for k in sorted(kinds)]},
        "final_evaluation_optimal": bool(evaluations[-1]["optimal"]) if evaluations else None,
        "energy_joules": energy,
        "sim_seconds": float(res["sim_seconds"]),
        "events": int(res["events"]),
        "trace_hash": res["trace_hash"],
        "corrupt_serial_frames": corrupt,
        "windows": [{"mean_global_reward": float(w["mean_global_reward"]),
                     "greedy_optimal": float(w["greedy_optimal"]), "start": w["window"] * WINDOW}
                    for w in room_res["windows"]],
        "snapshots": [snapshot(v) for v in room_res["snapshots"]],
        "motes": per_mote,
    })
    if evaluations is not None:
        steps = int(room_res["evaluation_iterations"])
        out["evaluation_messages"] = {
            "sent": evaluation_sent, "per_iteration": evaluation_sent / steps if steps else 0.0,
            "iterations": steps,
            "bytes_sent": sum(k["bytes_sent"] for k in evaluation_kinds.values()),
            "bytes_received": sum(k["bytes_received"] for k in evaluation_kinds.values()),
            "by_kind": [evaluation_kinds[k] for k in sorted(evaluation_kinds)]}
    if p.get("adversary"):
        # What passed the motes' link layer: the rogue's frames their AM layer
        # took, less those authentication refused (all refusals are the
        # rogue's: genuine traffic is never refused).
        refused = sum((m["final_report"] or {}).get("auth_forged", 0) + (m["final_report"] or {}).get(
            "auth_replayed", 0) for m in per_mote)
        out["adversary_sent"] = int(res["adversary_sent"])
        out["adversary_taken"] = int(res["adversary_taken"])
        out["adversary_refused"] = refused
        out["adversary_accepted"] = max(0, int(res["adversary_taken"]) - refused)
    if p.get("reboot"):
        out["reboots"] = int(res["reboots"])
        for m in per_mote:
            m["reboots"] = int(sim[m["mote"]]["reboots"])
    return out


def snapshot(v):
    return {"iteration": v["iteration"], "chosen": v["chosen"], "performed": v["performed"],
            "greedy": v["greedy"], "global_reward": v["global"], "local_rewards": v["local"],
            "states": v["state"]}


def write_result(result, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    paths.write_atomic(path, json.dumps(result, indent=1, sort_keys=True) + "\n")


def _current(r, p, build_hash):
    return r.get("build_hash") == build_hash and r.get("params_hash") == params_hash(p) and \
        all(r.get(k) == v for k, v in p.items())


def cached(path, p, build_hash, table=None):
    """What the result file at path holds for the run p of this build:
    ("current", result) when it records both this build's hash and these
    parameters' (and the parameters themselves); ("stale", None) when it is
    another build's or another parameters' result, to be run again and
    replaced; ("missing", None) when there is no readable file. With no
    file, a row of `table` (read_table) for it stands in (result_from_row)
    on the same terms."""
    try:
        with open(path) as f:
            r = json.load(f)
    except (OSError, ValueError):
        row = (table or {}).get(os.path.basename(path))
        if row is None:
            return "missing", None
        return ("current", result_from_row(row)) if _current(row, p, build_hash) else ("stale", None)
    if not isinstance(r, dict):
        return "missing", None
    if _current(r, p, build_hash):
        return "current", r
    return "stale", None


def read_result(path, p, build_hash):
    """A finished run's result if the file is there and is current (cached)."""
    return cached(path, p, build_hash)[1]


# --- runs.parquet: one row per run --------------------------------------------------
TABLE = "runs.parquet"
# Lists are left out of the table: the curves (windows), the snapshots, the
# messages by kind and everything per mote (motes); the result files hold them.


def table_row(result, name):
    """A result file's flat row: every scalar field, each scalar of a nested
    dict as PARENT_FIELD (energy_joules_cpu, cells_dark,
    messages_per_iteration), each message kind's counts as
    messages_KIND_FIELD (messages_reward_bytes_sent; the learner's kind
    names, evaluation_messages_... for the evaluation phases'), and the
    motes' radio figures and room traffic summed over the motes
    (radio_tx_bytes, room_messages_beacon_received); other lists left out."""
    row = {"file": name}
    for k, v in result.items():
        if isinstance(v, dict):
            for k2, v2 in v.items():
                if not isinstance(v2, (dict, list)):
                    row["%s_%s" % (k, k2)] = v2
        elif not isinstance(v, list):
            row[k] = v
    try:
        kinds = learners.get(result.get("algorithm")).kinds
    except learners.LearnerError:
        kinds = {}
    for part in ("messages", "evaluation_messages"):
        for entry in (result.get(part) or {}).get("by_kind", ()):
            kind = kinds.get(entry["kind"], "kind%d" % entry["kind"])
            for field, value in entry.items():
                if field != "kind":
                    row["%s_%s_%s" % (part, kind, field)] = value
    motes = result.get("motes") or ()
    for part, column in (("radio", "radio"), ("room_traffic", "room_messages"),
                         ("evaluation_room_traffic", "evaluation_room_messages")):
        sums = {}
        for m in motes:
            for k, v in (m.get(part) or {}).items():
                for field, value in (v.items() if isinstance(v, dict) else [(None, v)]):
                    key = "%s_%s" % (column, k if field is None else "%s_%s" % (k, field))
                    sums[key] = sums.get(key, 0) + value
        row.update(sums)
    return row


# The result's fields that are dicts, which table_row flattens to PARENT_FIELD.
NESTED = ("evaluation_messages", "energy_joules", "messages", "cells")


def result_from_row(row):
    """A result rebuilt from its runs.parquet row, for a run whose result
    file is not there: every field but the lists (curves, snapshots, per
    mote), the nested dicts (NESTED) put back, so that table_row gives the
    row again and summarize the same summary."""
    r = {}
    for column, value in row.items():
        if column == "file":
            continue
        parent = next((n for n in NESTED if column.startswith(n + "_")), None)
        if parent is None:
            r[column] = value
        else:
            r.setdefault(parent, {})[column[len(parent) + 1:]] = value
    return r


def compact(result):
    """What a sweep keeps in memory of a run once its file is written: the
    fields its table row holds (result_from_row), a quarter of the whole
    result's memory (14 KB against 60 for a CQL run), so a protocol of
    80,000 runs holds about 1 GB, not 5. table_row and summarize give the
    same from it as from the whole result."""
    return result_from_row(table_row(result, None))


def _parquet(out_dir, columns=None):
    """out_dir's runs.parquet as a pyarrow table (only `columns`, when
    given); None when there is none; ExperimentError when it is not a
    readable table."""
    path = os.path.join(out_dir, TABLE)
    if not os.path.isfile(path):
        return None
    import pyarrow.parquet
    try:
        table = pyarrow.parquet.read_table(path, columns=columns)
        table.column("file")
    except Exception as e:              # pyarrow's errors have no common base class
        raise ExperimentError("%s is not a readable Parquet table (%s)" % (path, str(e).splitlines()[0]))
    return table


def read_table(out_dir, wanted=None):
    """{result file name: row} of out_dir's runs.parquet (only the rows
    whose file name `wanted` accepts, when given: the others never become
    dicts, which for the protocol's 80,000 rows would be over a gigabyte);
    {} when there is none; ExperimentError when it is not a readable table."""
    table = _parquet(out_dir)
    if table is None:
        return {}
    if wanted is not None:
        import pyarrow
        files = table.column("file").to_pylist()
        table = table.take(pyarrow.array([i for i, f in enumerate(files) if f and wanted(f)], type=pyarrow.int64()))
    return {r["file"]: r for r in table.to_pylist() if r.get("file")}


def table_files(out_dir):
    """The result file names out_dir's runs.parquet has rows for, read from
    its file column alone; ExperimentError as read_table."""
    table = _parquet(out_dir, columns=["file"])
    return set() if table is None else {f for f in table.column("file").to_pylist() if f}


def is_result_name(name):
    return name.endswith(".json") and not name.startswith(("summary-", "."))


def write_table(out_dir, results=None):
    """runs.parquet in out_dir, written aside and moved in: a row for every
    run result file in the directory (results: {file name: result} already
    in memory, read from disk otherwise) and every row of the table before
    whose run has no file (read_table: a table is a record of its own),
    sorted by file name. Returns the number of rows."""
    import pyarrow
    import pyarrow.parquet
    results = dict(results or {})
    for name in sorted(os.listdir(out_dir)):
        if is_result_name(name) and name not in results:
            try:
                with open(os.path.join(out_dir, name)) as f:
                    r = json.load(f)
            except (OSError, ValueError):
                continue
            if isinstance(r, dict) and "params_hash" in r:
                results[name] = r
    try:
        kept = read_table(out_dir, wanted=lambda name: name not in results and
                          not os.path.exists(os.path.join(out_dir, name)))
    except ExperimentError:
        kept = {}                        # an unreadable table is rewritten from the files
    for name, row in kept.items():
        results[name] = result_from_row(row)
    # Column by column, a row at a time (80,000 rows as dicts would be a
    # gigabyte); columns in order of first appearance, None where a row has none.
    columns = {}
    for i, name in enumerate(sorted(results)):
        for c, v in table_row(results[name], name).items():
            if c not in columns:
                columns[c] = [None] * i
            columns[c].append(v)
        for values in columns.values():
            if len(values) == i:
                values.append(None)
    table = pyarrow.Table.from_pydict(columns)
    sink = pyarrow.BufferOutputStream()
    # zstd: the write-up commits these tables; 30 % smaller than the default snappy.
    pyarrow.parquet.write_table(table, sink, compression="zstd", compression_level=9)
    paths.write_atomic(os.path.join(out_dir, TABLE), sink.getvalue().to_pybytes())
    return len(results)


def summarize(results, optimal):
    """The summary of runs sharing algorithm, setting, environment and rho."""
    first = results[0]
    conv = [r["convergence_iteration"] for r in results if r["converged"]]
    # Results written before the online criterion had its own fields read it in `converged`.
    online = [r.get("online_converged", r["converged"]) for r in results]
    finals = {}
    for r in results:
        finals[r["final_greedy_joint_action"]] = finals.get(r["final_greedy_joint_action"], 0) + 1
    n = len(results)
    return {
        "algorithm": first["algorithm"],
        "setting": first["setting"],
        "setting_name": first["setting_name"],
        "environment": first["environment"],
        "rho": first["rho"] if first["environment"] != "deterministic" else None,
        "channel": first["channel"],
        "defines": first.get("defines"),
        "runs": n,
        "seeds": [r["seed"] for r in results],
        "iterations": first["iterations"],
        "evaluate_every": first.get("evaluate_every", 0),
        "evaluate_steps": first.get("evaluate_steps") if first.get("evaluate_every") else None,
        "converged_fraction": len(conv) / n,
        "online_converged_fraction": sum(online) / n,
        "greedy_optimal_share": statistics.mean(r["greedy_optimal_fraction"] for r in results),
        "median_convergence_iteration": statistics.median(conv) if conv else None,
        "mean_convergence_iteration": statistics.mean(conv) if conv else None,
        "messages_per_iteration": statistics.mean(r["messages"]["per_iteration"] for r in results),
        "energy_joules_total": _mean_or_none(r["energy_joules"]["total"] for r in results),
        "energy_joules_parts": {part: _mean_or_none(r["energy_joules"][part] for r in results)
                                for part in ("cpu", "radio", "led")},
        "cpu_energy": first.get("cpu_energy"),
        "auth": first.get("auth", True),
        "adversary": first.get("adversary"),
        "adversary_sent": _mean_or_none(r.get("adversary_sent") for r in results),
        "adversary_accepted": _mean_or_none(r.get("adversary_accepted") for r in results),
        "reboot": first.get("reboot"),
        "reboots": _mean_or_none(r.get("reboots") for r in results),
        "mean_global_reward": statistics.mean(r["mean_global_reward"] for r in results),
        "greedy_optimal_fraction": statistics.mean(r["greedy_optimal_fraction"] for r in results),
        "cells": {k: statistics.mean(r["cells"][k] for r in results) for k in ("dark", "lit_once", "overlit")},
        "lamp_energy": statistics.mean(r["lamp_energy"] for r in results),
        "optimal_joint_actions": optimal,
        "greedy_joint_actions": dict(sorted(finals.items(), key=lambda kv: (-kv[1], kv[0]))),
        "convergence_curve": convergence_curve(conv, n, first["iterations"]),
    }


def _mean_or_none(values):
    values = list(values)
    return None if any(v is None for v in values) else statistics.mean(values)


def convergence_curve(conv, runs, iterations, points=20):
    """Fraction of runs converged by iteration t, at `points` even steps."""
    out = []
    for i in range(1, points + 1):
        t = iterations * i // points
        out.append([t, sum(1 for c in conv if c <= t) / runs])
    return out
