"""The packet radio against the chip network, message by message: LightGrid
on Setting 2 on both targets (5 motes and the room node), for the same
firmware, seeds and time, and per mote and message kind what was sent,
received (in time or late), missed (waited for and not received in time) and
failed, next to what each channel saw: frames heard cleanly, lost to a
collision, and missed while transmitting or not listening.

A single seed says little: the motes' learning, and so their traffic's
timing, goes its own way on each target, and one seed's misses differ by as
much as the targets' means do; compare means over seeds."""

import statistics

FIELDS = ("sent", "received", "missed", "late", "failed")


def traffic(run):
    """{mote: {kind: {field: n}}} of a testbed run (run_sim or run_chip):
    the learner's kinds by number, the room's by name."""
    out = {}
    for mote, rep in run["motes"].items():
        kinds = dict(rep["traffic"])
        kinds.update(rep["room_traffic"])
        out[mote] = {k: {f: t[f] for f in FIELDS if f in t} for k, t in kinds.items()}
    return out


def channel(run):
    """{mote: {"heard", "collided", "not_listening"}}: frames as each
    target's channel judged them at each receiver, room node included."""
    if "sim" in run:
        from . import simrun
        return {m: {"heard": int(f["rx"]), "collided": int(f["collided"]), "not_listening": int(f["missed"])}
                for m, f in simrun.per_mote(run["sim"]).items()}
    return {m["id"]: {"heard": m["frames_heard"], "collided": m["frames_missed_collision"],
                      "not_listening": m["frames_missed_not_listening"]} for m in run["chip"]["per_mote"]}


def runs(learner, iterations=100, seeds=(1,)):
    """{"sim": [run per seed], "chip": [...]}: LightGrid with the packet
    radio and on mica2-net."""
    from . import experiment, handlers, simrun, testbed
    sim_dir = testbed.build_sim(learner, 2, iterations)
    room_image, mote_image = testbed.build_mica2(learner, 2, iterations)
    charges = handlers.charge_file(simrun.handler_table(experiment.APP, {"DRL": learner, "SETTING": "2"}), sim_dir)
    seconds = 1.0 + testbed.period_ms(learner, 2, image=mote_image) / 1024.0 * (iterations + 4)
    return {"sim": [testbed.run_sim(sim_dir, 5, seconds, seed=s, channel="radio", charges=charges) for s in seeds],
            "chip": [testbed.run_chip(room_image, mote_image, 5, seconds, seed=s) for s in seeds]}


def summary(target_runs):
    """Means over a target's runs: per mote, messages received and missed
    (all kinds) and the channel's counts; and their means over the motes."""
    per = {}
    for run in target_runs:
        t, c = traffic(run), channel(run)
        for mote, kinds in t.items():
            row = per.setdefault(mote, {"received": [], "missed": [], "heard": [], "collided": [],
                                        "not_listening": []})
            row["received"].append(sum(k.get("received", 0) for k in kinds.values()))
            row["missed"].append(sum(k.get("missed", 0) for k in kinds.values()))
            for f in ("heard", "collided", "not_listening"):
                row[f].append(c[mote][f])
    motes = {m: {f: statistics.mean(v) for f, v in row.items()} for m, row in sorted(per.items())}
    return {"motes": motes, "mean": {f: statistics.mean(r[f] for r in motes.values()) for f in
                                     ("received", "missed", "heard", "collided", "not_listening")}}


def compare(learner, iterations=100, seeds=(1,)):
    r = runs(learner, iterations, seeds)
    return summary(r["sim"]), summary(r["chip"])


def bench(out=print, learners=("il", "cql"), iterations=100, seeds=(1, 2, 3)):
    """radio_lightgrid_<learner>_<figure>: the motes' messages received and
    missed, and frames heard and collided at them, per mote (the mean over
    the motes and seeds) on each target, and sim/chip."""
    for learner in learners:
        sim, real = compare(learner, iterations, seeds)
        for f in ("received", "missed", "heard", "collided"):
            s, c = sim["mean"][f], real["mean"][f]
            out("radio_lightgrid_%s_%s_sim: %.1f" % (learner, f, s))
            out("radio_lightgrid_%s_%s_chip: %.1f" % (learner, f, c))
            out("radio_lightgrid_%s_%s_ratio: %s" % (learner, f, "%.3f" % (s / c) if c else "nan"))
        out("radio_lightgrid_%s_missed_per_mote_sim: %s" % (learner, " ".join(
            "%.1f" % r["missed"] for r in sim["motes"].values())))
        out("radio_lightgrid_%s_missed_per_mote_chip: %s" % (learner, " ".join(
            "%.1f" % r["missed"] for r in real["motes"].values())))
    out("figures: LightGrid on Setting 2, %d iterations, seeds %s, packet radio against mica2-net for the same "
        "firmware; received and missed: every message kind a mote waits for (the learner's and the room's), "
        "missed = not received in time; heard and collided: frames as each channel judged them at the mote"
        % (iterations, ",".join(str(s) for s in seeds)))
