"""The simulator benchmarks.

radio-counter: the radio-counter application for 2 and for 100 motes over one
simulated hour, on the packet-level radio. Motes stand on a square grid and
hear their 8 neighbours. A scaling sweep then gives the cost per event from 10
to 1,000 motes, each case simulating 100 mote-hours.

lightgrid: one light-grid run of each learner, 60,000 iterations of the 5
motes of Setting 2 (deterministic), with the ideal channel and with the
packet-level radio; the wall time of the simulation itself (simapp's own
clock, so process start-up is not counted), what 2,000 such runs cost on
this machine's cores, and the RAM the learner takes on one mote (its tables,
and all its state; memory.py)."""

import os
import statistics
import tempfile

from . import experiment, memory, simrun, topology

APP = "tests/RadioCounter"


MIN_TOTAL_WALL = 1.0   # short cases repeat until they add up to this much timing


def measure(sim_dir, tmp, motes, seconds, repeat):
    """Median events and wall seconds over at least `repeat` runs (seeds 1, 2, ...),
    more while they add up to under MIN_TOTAL_WALL seconds."""
    topo = os.path.join(tmp, "grid-%d.txt" % motes)
    topology.write(topo, topology.grid_links(motes))
    runs = []
    while len(runs) < repeat or sum(float(r["wall_seconds"]) for r in runs) < MIN_TOTAL_WALL:
        runs.append(simrun.batch(sim_dir, motes=motes, seconds=seconds, seed=1 + len(runs) % repeat,
                                 topology=topo))
    return (statistics.median(int(r["events"]) for r in runs),
            statistics.median(float(r["wall_seconds"]) for r in runs), len(runs))


def lightgrid(repeat=3, iterations=60000, out=print):
    cores = os.cpu_count() or 1
    from . import results
    protocol = 0.0        # seconds of simulation in the protocol's main sweep
    for algorithm in experiment.algorithms():
        sim_dir = experiment.build(algorithm, "2")
        ram = memory.learner_ram(sim_dir)
        out("lightgrid_%s_table_ram_bytes: %d" % (algorithm, ram["tables"]))
        out("lightgrid_%s_learner_ram_bytes: %d" % (algorithm, ram["total"]))
        for channel in experiment.CHANNELS:
            walls, events = [], []
            for seed in range(1, repeat + 1):
                r = simrun.batch(sim_dir, setting=experiment.setting_file("2"), iterations=iterations,
                                 seed=seed, channel=channel, boot_spread=experiment.BOOT_SPREAD)
                walls.append(float(r["wall_seconds"]))
                events.append(int(r["events"]))
            name = "lightgrid_%s_%s" % (algorithm, channel)
            wall = statistics.median(walls)
            out("%s_iterations: %d" % (name, iterations))
            out("%s_events: %d" % (name, statistics.median(events)))
            out("%s_wall_seconds: %.4f" % (name, wall))
            out("%s_2000_runs_minutes_on_%d_cores: %.2f" % (name, cores, 2000 * wall / cores / 60))
            if channel == "ideal":
                protocol += len(results.SETTINGS) * results.MAIN_RUNS * wall
    if iterations == results.ITERATIONS:
        # The floor under the protocol's main sweep: its simulations alone,
        # Setting 2's run times standing for every setting's, before any
        # process, decoding or scheduling cost (lightgrid results times the
        # whole).
        out("lightgrid_main_sweep_simulation_hours_on_%d_cores: %.2f" % (cores, protocol / cores / 3600))
    out("figures: medians over %d seeds" % repeat)


def run(seconds=3600, repeat=5, cases=(2, 100), scaling=(10, 30, 300, 1000), out=print):
    sim_dir = simrun.build(APP)
    per_event = {}
    with tempfile.TemporaryDirectory() as tmp:
        for motes in cases:
            events, wall, runs = measure(sim_dir, tmp, motes, seconds, repeat)
            name = "radio_counter_%d_motes" % motes
            out("%s_runs: %d" % (name, runs))
            out("%s_sim_seconds: %d" % (name, seconds))
            out("%s_events: %d" % (name, events))
            out("%s_wall_seconds: %.4f" % (name, wall))
            out("%s_events_per_second: %.0f" % (name, events / wall))
            out("%s_sim_to_wall: %.0f" % (name, seconds / wall))
            out("%s_ns_per_event: %.1f" % (name, 1e9 * wall / events))
            per_event[motes] = wall / events
        if len(cases) == 2:
            a, b = cases
            out("cost_per_event_ratio_%d_to_%d: %.2f" % (b, a, per_event[b] / per_event[a]))
        for motes in scaling:
            events, wall, _ = measure(sim_dir, tmp, motes, 100 * 3600 / motes, max(1, repeat // 2))
            out("scaling_%d_motes_ns_per_event: %.1f" % (motes, 1e9 * wall / events))
    out("figures: medians over the runs of each case")
