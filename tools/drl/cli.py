"""lightgrid: the project's command line (see `lightgrid --help`)."""

import argparse
import json
import os
import signal
import sys
import tempfile

from . import bench, dump, experiment, messages, paths, report, results, room, runner, simrun, topology, watch

RADIO_COUNTER = "tests/RadioCounter"
REPORT = (os.path.join(paths.ROOT, "apps", "tests", "RadioCounter", "RadioCounter.h"), "radio_count_report")


def fail(msg, code=2):
    print("lightgrid: error: %s" % msg, file=sys.stderr)
    sys.exit(code)


def interrupted(e, out):
    """Ctrl-C in a sweep (runner.Interrupted e): what is done, and exit 130.
    On a terminal the progress line is still open: the message goes below it."""
    print("%slightgrid: interrupted: %d of %d runs are done, their results in %s; the same command resumes "
          "from there" % ("\n" if sys.stderr.isatty() else "", e.done, e.total, out), file=sys.stderr)
    sys.exit(130)


def probability(text):
    try:
        p = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("'%s' is not a number" % text)
    if not 0.0 <= p <= 1.0:
        raise argparse.ArgumentTypeError("probability %s outside [0, 1]" % text)
    return p


def positive(kind):
    def parse(text):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError("'%s' is not a %s" % (text, kind.__name__))
        if v <= 0:
            raise argparse.ArgumentTypeError("%s must be positive" % text)
        return v
    return parse


def non_negative_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError("'%s' is not a whole number" % text)
    if v < 0:
        raise argparse.ArgumentTypeError("%s is negative" % text)
    return v


def cmd_sim(args):
    """One radio-counter simulation, summarised per mote from its serial reports."""
    from drl import messages
    sim_dir = simrun.build(RADIO_COUNTER)
    cls = messages.load(*REPORT)
    with tempfile.TemporaryDirectory() as tmp:
        topo = args.topology
        if topo == "grid":
            topo = os.path.join(tmp, "grid.txt")
            topology.write(topo, topology.grid_links(args.motes))
        charges = None
        if not args.no_energy:
            from drl import handlers
            try:
                charges = handlers.charge_file(simrun.handler_table(RADIO_COUNTER), sim_dir)
            except handlers.HandlerError as e:
                fail(str(e))
        res = simrun.batch(sim_dir, motes=args.motes, seconds=args.seconds, seed=args.seed,
                           channel=args.channel, loss=args.loss or None, topology=topo,
                           serial_dir=tmp, per_mote=True, charges=charges)
        reports = {}
        for m in range(args.motes):
            with open(os.path.join(tmp, "mote-%d.bin" % m), "rb") as f:
                records, _ = dump.decode_stream(f.read(), cls)
            reports[m] = records[-1] if records else None
    energy = simrun.per_mote(res)
    summary = {
        "motes": args.motes, "seconds": args.seconds, "seed": args.seed, "channel": args.channel,
        "loss": args.loss, "events": int(res["events"]), "wall_seconds": float(res["wall_seconds"]),
        "tx_packets": int(res["tx_packets"]), "rx_packets": int(res["rx_packets"]),
        "rx_collided": int(res["rx_collided"]), "rx_lost": int(res["rx_lost"]),
        "energy_joules_total": simrun.figure(res["energy_joules_total"]),
        "per_mote": [{"mote": m, "report": reports[m], "energy_joules": simrun.figure(energy[m]["energy_j"])}
                     for m in range(args.motes)],
    }
    if args.json:
        json.dump(summary, sys.stdout, indent=1)
        print()
        return
    print("radio-counter simulation: %d motes, %g s simulated, %s channel, seed %d%s"
          % (args.motes, args.seconds, args.channel, args.seed,
             ", link loss %g" % args.loss if args.loss else ""))
    print("ran %d events in %.3f s of wall time (%.1f million events/s)"
          % (summary["events"], summary["wall_seconds"],
             summary["events"] / max(summary["wall_seconds"], 1e-9) / 1e6))
    print()
    print("%5s %8s %10s %8s %12s %10s" % ("mote", "sent", "received", "failed", "last heard", "energy J"))
    for m in range(args.motes):
        r = reports[m]
        if r is None:
            print("%5d %s" % (m, "no report on its serial port yet"))
            continue
        joules = summary["per_mote"][m]["energy_joules"]
        print("%5d %8d %10d %8d %12d %10s" % (m, r["sent"], r["received"], r["send_failed"],
                                             r["last_counter"], "-" if joules is None else "%.3f" % joules))
    print()
    print("radio: %d frames sent, %d received, %d lost to collisions, %d to link loss"
          % (summary["tx_packets"], summary["rx_packets"], summary["rx_collided"], summary["rx_lost"]))
    if summary["energy_joules_total"] is None:
        print("energy: not charged (--no-energy): the CPU's share needs the image's handler table")
    else:
        print("energy of all motes: %.3f J (the CPU's charged per handler run as measured on the Mica2)"
              % summary["energy_joules_total"])
    print("(mote counters are the last report each mote wrote to its serial port, every 10 s)")


def words(kind, name):
    """A comma-separated list of values of one kind."""
    def parse(text):
        items = [t.strip() for t in text.split(",") if t.strip()]
        if not items:
            raise argparse.ArgumentTypeError("no %s given" % name)
        return [kind(t) for t in items]
    return parse


def check_choices(values, known, what):
    for v in values:
        if v not in known:
            fail("no %s '%s' (known: %s)" % (what, v, ", ".join(known)))


def output_dir(path, flag):
    """A directory results can be written into, made if need be: checked
    before any run, so a bad path costs nothing."""
    if os.path.exists(path) and not os.path.isdir(path):
        fail("%s %s is a file, not a directory" % (flag, path))
    try:
        os.makedirs(path, exist_ok=True)
        probe = tempfile.NamedTemporaryFile(dir=path, prefix=".write-check-")
        probe.close()
    except OSError as e:
        fail("%s %s: cannot write there: %s" % (flag, path, e.strerror or e))


def cmd_run(args):
    output_dir(args.out, "--out")
    check_choices(args.algorithm, experiment.algorithms(), "algorithm")
    check_choices(args.environment, experiment.ENVIRONMENTS, "environment")
    if args.evaluate_every < 0:
        fail("--evaluate-every %d: a number of iterations, 0 for no evaluation phases" % args.evaluate_every)
    if not 1 <= args.evaluate_steps <= 255:
        fail("--evaluate-steps %d: an evaluation phase has 1 to 255 iterations" % args.evaluate_steps)
    optimal, reboot = {}, None
    for setting in args.setting:
        try:
            s = room.load_setting(experiment.setting_file(setting))
        except room.SettingError as e:
            fail(str(e))
        best, joint = s.optimal_set()
        optimal[setting] = joint
        if args.reboot is not None:
            try:
                reboot = experiment.parse_reboot(args.reboot, s.motes, args.iterations)
            except experiment.ExperimentError as e:
                fail(str(e))
    groups = []
    for a in args.algorithm:
        for setting in args.setting:
            for env in args.environment:
                for rho in (args.rho if env != "deterministic" else args.rho[:1]):
                    groups.append([experiment.params(a, setting, env, rho, args.iterations, args.seed + k,
                                                     args.channel, args.loss, energy=not args.no_energy,
                                                     auth=not args.no_auth, adversary=args.adversary,
                                                     reboot=reboot, evaluate_every=args.evaluate_every,
                                                     evaluate_steps=args.evaluate_steps)
                                    for k in range(args.runs)])
    runs = [p for g in groups for p in g]
    stats = {}
    try:
        results = runner.run_all(runs, args.out, jobs=args.jobs, force=args.force,
                                 progress=not args.quiet, stats=stats)
    except runner.Interrupted as e:
        interrupted(e, args.out)
    except OSError as e:      # a full disk, say: the result files written are whole
        fail("cannot write results into %s: %s; the same command resumes from the runs already written"
             % (args.out, e.strerror or e))
    if not args.quiet:
        print("lightgrid: %s" % runner.describe(stats), file=sys.stderr)
    summaries = write_summaries(groups, results, optimal, args.out)
    if args.json:
        json.dump(summaries[0] if len(summaries) == 1 else summaries, sys.stdout, indent=1)
        print()
        return
    for i, summary in enumerate(summaries):
        if i:
            print()
        print_summary(summary, args.out)


def cmd_sweep(args):
    """A grid of runs on Dask distributed (drl.sweep)."""
    from drl import sweep
    output_dir(args.out, "--out")
    check_choices(args.algorithm, experiment.algorithms(), "algorithm")
    check_choices(args.environment, experiment.ENVIRONMENTS, "environment")
    preset = sweep.PRESETS[args.preset]
    runs = args.runs or preset["runs"]
    iterations = args.iterations or preset["iterations"]
    optimal = {}
    for setting in args.setting:
        try:
            optimal[setting] = room.load_setting(experiment.setting_file(setting)).optimal_set()[1]
        except room.SettingError as e:
            fail(str(e))
    try:
        params = [sweep.parse_param(text) for text in args.param or ()]
        names = [n for n, _ in params]
        if len(set(names)) != len(names):
            raise sweep.SweepError("--param %s is given twice" % [n for n in names if names.count(n) > 1][0])
        params = sweep.check_params(params, args.algorithm, args.setting[0])
        groups = sweep.grid(args.algorithm, args.setting, args.environment, args.rho, params, runs, iterations,
                            seed=args.seed, channel=args.channel, energy=not args.no_energy,
                            evaluate_every=args.evaluate_every, evaluate_steps=args.evaluate_steps)
    except (sweep.SweepError, experiment.ExperimentError, simrun.RunError) as e:
        fail(str(e))
    all_runs = [p for g in groups for p in g]
    # Every configuration built before the cluster starts: a value a learner
    # rejects fails its build, and no run has started.
    prepared = {}
    for key in dict.fromkeys(experiment.config_of(p) for p in all_runs):
        try:
            prepared[key] = experiment.prepare(*key)
        except (simrun.RunError, experiment.ExperimentError) as e:
            lines = str(e).strip().splitlines()
            errors = [l for l in lines if "error" in l.lower() and not l.startswith("make ")]
            fail("%s%s: the build refuses it: %s" % (key[0], " with " + key[2] if key[2] else "",
                                                     (errors or lines[-1:] or ["make failed"])[0].strip()))
    try:
        client, cluster = sweep.connect(args.scheduler, args.workers, timeout=args.connect_timeout)
    except sweep.SweepError as e:
        fail(str(e))
    stats = {}
    quiet = args.quiet
    try:
        if not quiet:
            where = args.scheduler or "a local cluster"
            print("lightgrid: sweep of %d runs (%d grid points x %d seeds, %d iterations each) on %s, "
                  "%d worker%s" % (len(all_runs), len(groups), runs, iterations, where,
                                   len(client.scheduler_info()["workers"]),
                                   "" if len(client.scheduler_info()["workers"]) == 1 else "s"), file=sys.stderr)
        results = sweep.run_sweep(all_runs, args.out, client, force=args.force,
                                  progress=not quiet, stats=stats, ship=args.ship,
                                  prepared=prepared)
    except runner.Interrupted as e:
        interrupted(e, args.out)
    except sweep.SweepError as e:
        fail("%s; the runs finished before it are in %s" % (e, args.out), code=1)
    except OSError as e:
        fail("cannot write results into %s: %s; the same command resumes from the runs already written"
             % (args.out, e.strerror or e))
    finally:
        sweep.close(client, cluster)
    if not quiet:
        print("lightgrid: %s%s" % (runner.describe(stats), ", builds sent to the workers as %s" % stats["shipped"]
                                    if "shipped" in stats else ""), file=sys.stderr)
    summaries = write_summaries(groups, results, optimal, args.out)
    if args.json:
        json.dump(summaries[0] if len(summaries) == 1 else summaries, sys.stdout, indent=1)
        print()
        return
    for i, summary in enumerate(summaries):
        if i:
            print()
        print_summary(summary, args.out)


def write_summaries(groups, results, optimal, out):
    """Each group's summary file, and runs.parquet: the summaries."""
    summaries = []
    try:
        for g in groups:
            summary = experiment.summarize([results[experiment.run_name(p)] for p in g], optimal[g[0]["setting"]])
            summary["result_files"] = [experiment.run_name(p) + ".json" for p in g]   # in the same directory
            name = "summary-" + experiment.case_name(g[0])
            experiment.write_result(summary, os.path.join(out, name + ".json"))
            summaries.append(summary)
        experiment.write_table(out, {experiment.run_name(p) + ".json": results[experiment.run_name(p)]
                                     for g in groups for p in g})
    except OSError as e:
        fail("cannot write the summaries into %s: %s; the result files are whole, and the same command "
             "writes them from there" % (out, e.strerror or e))
    return summaries


def print_summary(s, out):
    env = s["environment"] + (" (rho %g)" % s["rho"] if s["rho"] is not None else "")
    seeds = s["seeds"]
    print("%s%s on %s, %s environment, %s channel: %d run%s of %d iterations (seed%s %s)"
          % (s["algorithm"].upper(), " (%s)" % s["defines"] if s.get("defines") else "", s["setting_name"], env,
             s["channel"], s["runs"],
             "s" if s["runs"] > 1 else "", s["iterations"], "s" if len(seeds) > 1 else "",
             "%d-%d" % (seeds[0], seeds[-1]) if len(seeds) > 1 else seeds[0]))
    conv = s["converged_fraction"]
    line = "converged: %d of %d runs (%.0f%%)" % (round(conv * s["runs"]), s["runs"], 100 * conv)
    if s["median_convergence_iteration"] is not None:
        line += ", median convergence at iteration %d (mean %.0f)" % (
            s["median_convergence_iteration"], s["mean_convergence_iteration"])
    if s.get("evaluate_every"):
        online = s["online_converged_fraction"]
        line += "; read on the greedy policy, played every %d iterations for %d (online criterion: %d of %d)" % (
            s["evaluate_every"], s["evaluate_steps"], round(online * s["runs"]), s["runs"])
    else:
        line += "; online criterion (no evaluation phases)"
    print(line)
    print("optimal joint actions: %s" % ", ".join(s["optimal_joint_actions"]))
    finals = ", ".join("%s x%d" % kv for kv in s["greedy_joint_actions"].items())
    print("final greedy joint actions: %s" % finals)
    cells = s["cells"]
    print("mean global reward: %.1f per iteration; cells lit once %.0f%%, over-lit %.0f%%, dark %.0f%%"
          % (s["mean_global_reward"], 100 * cells["lit_once"], 100 * cells["overlit"], 100 * cells["dark"]))
    print("messages per iteration: %.2f" % s["messages_per_iteration"])
    if s.get("adversary"):
        print("adversary %s: %.0f frames sent, %.0f accepted by the motes (%s)"
              % (s["adversary"], s["adversary_sent"], s["adversary_accepted"],
                 "messages authenticated" if s.get("auth", True) else "no authentication"))
    if s.get("reboot"):
        print("rebooted: %s (mote:iteration; off when the room beacons it, on again 300 ms later), "
              "%g reboots per run" % (s["reboot"], s["reboots"]))
    parts = s["energy_joules_parts"]
    if s["energy_joules_total"] is not None:
        print("energy of the motes over the run: %.1f J (CPU %.1f, radio %.1f, LEDs %.1f)"
              % (s["energy_joules_total"], parts["cpu"], parts["radio"], parts["led"]))
    else:
        print("energy of the motes over the run: radio %.1f J, LEDs %.1f J; CPU %s"
              % (parts["radio"], parts["led"], (s.get("cpu_energy") or "unknown").replace("unknown: ", "unknown (") + ")"))
    curve = s["convergence_curve"]
    marks = [c for c in curve if c[0] in (curve[len(curve) // 4 - 1][0], curve[len(curve) // 2 - 1][0],
                                          curve[-1][0])]
    print("runs converged by iteration: %s" % ", ".join("%d: %.0f%%" % (t, 100 * f) for t, f in marks))
    files = [os.path.join(out, f) for f in s["result_files"]]
    print("result files: %s" % (files[0] if len(files) == 1 else "%s ... (%d files)" % (files[0], len(files))))


def cmd_watch(args):
    check_choices([args.algorithm], experiment.algorithms(), "algorithm")
    try:
        setting = room.load_setting(experiment.setting_file(args.setting))
    except room.SettingError as e:
        fail(str(e))
    at = sorted(set(args.at or watch.default_iterations(args.iterations)))
    bad = [t for t in at if t >= args.iterations]
    if bad:
        fail("--at %d is not below --iterations %d" % (bad[0], args.iterations))
    p = experiment.params(args.algorithm, args.setting, args.environment, args.rho, args.iterations,
                          args.seed, args.channel)
    result = experiment.run(p, snapshots=at)
    if args.png:
        watch.draw_png(setting, result, args.png)
        print("wrote %s" % args.png)
    else:
        watch.draw_text(setting, result, sys.stdout)


def cmd_report(args):
    if args.to:
        if args.energy or args.png or args.format != "markdown":
            fail("--to writes every table and figure; --energy, --png and --format are for the terminal table")
        written = report.write_report(args.out, args.to, with_memory=not args.no_memory)
        print("wrote %s and %d more files (%d CSV tables, %d PNG figures) into %s" % (
            os.path.basename(written[0]), len(written) - 1, sum(w.endswith(".csv") for w in written),
            sum(w.endswith(".png") for w in written), args.to), file=sys.stderr)
        return
    summaries = report.load_summaries(args.out)
    if args.energy:
        report.energy_markdown(summaries, sys.stdout)
        return
    table = report.rows(summaries)
    (report.csv if args.format == "csv" else report.markdown)(table, sys.stdout)
    if args.png:
        report.convergence_plot(summaries, args.png)
        print("wrote %s" % args.png, file=sys.stderr)


def cmd_results(args):
    """The thesis's protocol and docs/results.md (drl.results)."""
    output_dir(args.out, "--out")
    output_dir(args.figures, "--figures")
    if os.path.isdir(args.doc):
        fail("--doc %s is a directory, not a file" % args.doc)
    dirs = {name: os.path.join(args.out, name) for name in ("main", "rho", "sensitivity")}
    try:
        if not args.write_only:
            dirs = results.run(args.out, args.runs, args.side_runs, args.iterations, workers=args.workers,
                               scheduler=args.scheduler, quiet=args.quiet, archive=args.figures)
        written = results.write(dirs, args.doc, args.figures, side_runs=args.side_runs)
    except (results.ResultsError, report.ReportError, experiment.ExperimentError) as e:
        fail(str(e))
    print("wrote %s and %d files of the sweeps' reports under %s" % (args.doc, len(written) - 1, args.figures),
          file=sys.stderr)


def cmd_bench(args):
    if args.case in ("all", "lightgrid"):
        bench.lightgrid()
    if args.case in ("all", "radio-counter"):
        bench.run(seconds=args.seconds or 3600, repeat=args.repeat)
    if args.case in ("all", "chip"):
        from drl import chip
        try:
            chip.bench(seconds=args.seconds or 20)
        except chip.ChipError as e:
            fail(str(e))
    if args.case in ("all", "energy"):
        from drl import chip, energy, testbed
        try:
            energy.bench()
        except (chip.ChipError, testbed.TestbedError, energy.EnergyError) as e:
            fail(str(e))
    if args.case in ("all", "auth"):
        from drl import authbench, chip, testbed
        try:
            authbench.bench()
        except (chip.ChipError, testbed.TestbedError, experiment.ExperimentError) as e:
            fail(str(e))
    if args.case in ("all", "sweep"):
        from drl import sweep
        sweep.bench()
    if args.case in ("all", "checkpoint"):
        from drl import chip, ckptbench, testbed
        try:
            ckptbench.bench()
        except (chip.ChipError, testbed.TestbedError, experiment.ExperimentError) as e:
            fail(str(e))
    if args.case in ("all", "testbed"):
        from drl import chip, testbed
        try:
            testbed.bench(iterations=args.iterations or 120)
        except (chip.ChipError, testbed.TestbedError) as e:
            fail(str(e))


def non_negative_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("'%s' is not a number" % text)
    if not v >= 0:
        raise argparse.ArgumentTypeError("%s is negative" % text)
    return v


def cmd_chip(args):
    """Mica2 firmware images on simulated chips (mica2-net), summarised per mote."""
    from drl import chip, messages
    try:
        report = chip.simulate(args.mote, args.seconds, topology=args.topology, loss=args.loss,
                               seed=args.seed, serial_dir=args.serial_dir, boot_spread=args.boot_spread)
    except (chip.ChipError, messages.MessageError, OSError) as e:
        fail(str(e))
    if args.json:
        json.dump(report, sys.stdout, indent=1)
        print()
    else:
        for line in chip.summary_lines(report):
            print(line)
    for line in report["errors"]:
        print("lightgrid: %s" % line, file=sys.stderr)
    if report["exit_status"]:
        sys.exit(1)


def cmd_checkpoint(args):
    from drl import checkpoint
    try:
        image = checkpoint.read_image(args.file)
    except checkpoint.CheckpointError as e:
        fail(str(e))
    if args.json:
        slots = [{k: v for k, v in s.items() if k != "body"} for s in checkpoint.slots(image)]
        last = checkpoint.latest(image)
        print(json.dumps({"slots": slots, "resumes_from": last["slot"] if last else None}, indent=1))
    else:
        print("\n".join(checkpoint.describe(image)))


def cmd_dump(args):
    cls = dump.message_class(args.message) if args.message else None
    if args.port:
        return dump_port(args, cls)
    from tinyos import serial as tos_serial
    try:
        capture = open(args.file, "rb")
    except OSError as e:
        fail("%s: %s" % (args.file, e.strerror))
    decoder = tos_serial.FrameDecoder()
    try:
        with capture:
            if args.output:
                # Written aside and moved in: an earlier output survives a failed write.
                with paths.atomic_file(args.output) as out:
                    written = write_capture(capture, decoder, args.format, cls, out)
            else:
                written = write_capture(capture, decoder, args.format, cls, sys.stdout)
    except OSError as e:
        fail("cannot write %s: %s" % (args.output or "the records", e.strerror or e), code=1)
    if dump.corrupt_count(decoder.stats):
        fail("%s: %s; the %d good frame(s) were written" % (args.file, dump.corrupt_summary(decoder.stats),
                                                             written), code=1)
    if not written:
        fail("%s: no serial frames found" % args.file, code=1)


def write_capture(capture, decoder, fmt, cls, out):
    """A capture file's records into out, streamed; how many."""
    if fmt == "json":
        return write_dump(dump.read_records(capture, decoder, cls), fmt, cls, out)
    writer = dump.RecordWriter(out, fmt, cls)
    written = 0
    for rows in dump.read_rows(capture, decoder, cls):
        writer.csv.writerows(rows)
        written += len(rows)
    return written


def write_dump(records, fmt, cls, out, lines=False, flush=False):
    writer = dump.RecordWriter(out, fmt, cls, lines=lines)
    for r in records:
        writer.write(r)
        if flush:
            out.flush()
    writer.close()
    return writer.count


def dump_port(args, cls):
    """Writes a record for every good frame from a live port as it comes
    (JSON: an object a line), until ^C."""
    try:
        import serial as pyserial
    except ImportError:
        fail("reading a port needs pyserial (run make deps)")
    from tinyos import serial as tos_serial
    try:
        port = pyserial.Serial(args.port, args.baud, timeout=0.5)
    except (OSError, ValueError) as e:
        fail("%s: %s" % (args.port, e))
    decode = messages.decoder(cls) if cls is not None else None
    decoder = tos_serial.FrameDecoder()

    def records():
        while True:
            yield from dump.records_of(decoder.feed(port.read(256)), decoder.stats, cls, decode)
    try:
        out = open(args.output, "w") if args.output else sys.stdout
    except OSError as e:
        fail("cannot write %s: %s" % (args.output, e.strerror))
    try:
        write_dump(records(), args.format, cls, out, lines=True, flush=True)
    except KeyboardInterrupt:
        pass
    except OSError as e:
        fail("cannot write %s: %s" % (args.output or "the records", e.strerror or e), code=1)
    finally:
        if out is not sys.stdout:
            out.close()


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Every option's default after its help (unless the help says it), and
    the epilog's example as written."""

    def _get_help_string(self, action):
        text = action.help or ""
        if not action.option_strings or "default" in text or action.default in (None, False, argparse.SUPPRESS):
            return text
        value = action.default
        if isinstance(value, (list, tuple)):
            value = ",".join(str(v) for v in value)
        return (text + " " if text else "") + "(default: %s)" % str(value).replace("%", "%%")


def subcommand(sub, name, example, **kw):
    """A subcommand whose help ends with an example of its use."""
    return sub.add_parser(name, formatter_class=HelpFormatter, epilog="example:\n  %s" % example, **kw)


class OneLineParser(argparse.ArgumentParser):
    """Usage mistakes are one line naming the problem, and exit status 2."""

    def add_argument(self, *args, **kw):
        # argparse prints nothing for an option without help, so not its
        # default either.
        if kw.get("help") is None and kw.get("default") not in (None, False) and args[0].startswith("-"):
            kw["help"] = "(default: %(default)s)"
        return super().add_argument(*args, **kw)

    def error(self, message):
        fail("%s: %s" % (self.prog, message))


def parser():
    p = OneLineParser(prog="lightgrid", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND",
                           parser_class=OneLineParser)

    s = subcommand(sub, "radio-counter", "lightgrid radio-counter --motes 20 --seconds 60 --loss 0.1",
                   help="the radio-counter demo (apps/tests/RadioCounter: every mote broadcasts a count "
                        "4 times a second) simulated and summarised")
    s.add_argument("--motes", type=positive(int), default=10)
    s.add_argument("--seconds", type=positive(float), default=600.0)
    s.add_argument("--seed", type=non_negative_int, default=1)
    s.add_argument("--channel", choices=("radio", "ideal"), default="radio")
    s.add_argument("--loss", type=probability, default=0.0, help="loss probability of every link")
    s.add_argument("--topology", help="a topology file (gain/loss lines), or 'grid'")
    s.add_argument("--json", action="store_true", help="print the summary as JSON")
    s.add_argument("--no-energy", action="store_true",
                   help="do not measure the Mica2 image's handler table; CPU energy is then unknown")
    s.set_defaults(func=cmd_sim)

    r = subcommand(sub, "run", "lightgrid run -a il,dvf -s 1,2 --runs 20 -o results/",
                   help="light-grid runs in the simulator: a result file per run and a summary")
    r.add_argument("--algorithm", "-a", type=words(str, "algorithm"), default=["il"],
                   help="learner(s), comma-separated: %s" % ", ".join(experiment.algorithms()))
    r.add_argument("--setting", "-s", type=words(str, "setting"), default=["2"],
                   help="setting number(s) 1-4 or setting file(s), comma-separated")
    r.add_argument("--environment", "-e", type=words(str, "environment"), default=["deterministic"],
                   help="deterministic, partial, full (comma-separated)")
    r.add_argument("--rho", type=words(probability, "rho"), default=[0.2],
                   help="stochasticity of T(rho) for the stochastic environments (comma-separated)")
    r.add_argument("--iterations", "-n", type=positive(int), default=60000)
    r.add_argument("--runs", type=positive(int), default=10, help="runs of each case, seeds SEED, SEED+1, ...")
    r.add_argument("--seed", type=non_negative_int, default=1)
    r.add_argument("--channel", choices=experiment.CHANNELS, default="ideal",
                   help="ideal channel or the packet-level radio")
    r.add_argument("--loss", type=probability, default=0.0,
                   help="loss probability of every radio link (needs --channel radio)")
    r.add_argument("--out", "-o", default=os.path.join(paths.ROOT, "results"),
                   help="directory for result files (default: results/)")
    r.add_argument("--jobs", "-j", type=positive(int), default=os.cpu_count() or 1,
                   help="runs in parallel (default: one per CPU)")
    r.add_argument("--force", action="store_true", help="rerun cases whose result file exists")
    r.add_argument("--quiet", "-q", action="store_true", help="no progress display")
    r.add_argument("--json", action="store_true", help="print the summary as JSON")
    r.add_argument("--no-energy", action="store_true",
                   help="do not build and measure the Mica2 image's handler table (make mica2 handlers); "
                        "CPU and total energy are then unknown (null)")
    r.add_argument("--adversary", metavar="ATTACK[:NAME=VALUE,...]",
                   help="a rogue radio attacks the motes' messages: forge[:value=V,types=T+T] (spoofed value and "
                        "reward messages), replay[:delay=S] (genuine frames sent again S s later, default 1), "
                        "jam[:share=P] (10 ms noise bursts in a share P of the time, default 0.1)")
    r.add_argument("--reboot", metavar="MOTE:ITERATION[,...]",
                   help="power-cycle motes mid-run: each is switched off when the room beacons that iteration "
                        "and on again 300 ms later, booting afresh (RAM lost, EEPROM kept)")
    r.add_argument("--no-auth", action="store_true",
                   help="motes whose radio does not authenticate (AUTH=0 builds); by default every "
                        "neighbour and room message carries a counter and a Chaskey-12 tag")
    r.add_argument("--evaluate-every", type=int, default=experiment.EVALUATE_EVERY, metavar="E",
                   help="after every E iterations and after the last, an evaluation phase: the team plays "
                        "greedily in the deterministic room and learns nothing, then the light is put back; "
                        "convergence is read on these phases (0: none, the online criterion)")
    r.add_argument("--evaluate-steps", type=int, default=experiment.EVALUATE_STEPS, metavar="K",
                   help="iterations of an evaluation phase; its last joint action is the phase's result")
    r.set_defaults(func=cmd_run)

    sw = subcommand(sub, "sweep", "lightgrid sweep --preset quick -a il,dvf -s 2 --param DRL_GAMMA16=32768,58982",
                    help="a grid of runs (learners x settings x environments x rho x -D values x "
                         "seeds) on Dask distributed: a local cluster, or --scheduler")
    sw.add_argument("--preset", choices=("thesis", "quick", "ci"), default="thesis",
                    help="sizes: thesis (default) 2,000 runs of 60,000 iterations per grid point; quick 20 of "
                         "10,000; ci 2 of 300 (--runs and --iterations override)")
    sw.add_argument("--algorithm", "-a", type=words(str, "algorithm"), default=["il"],
                    help="learner(s), comma-separated: %s" % ", ".join(experiment.algorithms()))
    sw.add_argument("--setting", "-s", type=words(str, "setting"), default=["2"],
                    help="setting number(s) 1-4 or setting file(s), comma-separated")
    sw.add_argument("--environment", "-e", type=words(str, "environment"), default=["deterministic"],
                    help="deterministic, partial, full (comma-separated)")
    sw.add_argument("--rho", type=words(probability, "rho"), default=[0.2],
                    help="stochasticity of T(rho) for the stochastic environments (comma-separated)")
    sw.add_argument("--param", "-p", action="append", metavar="NAME=V1[,V2...]",
                    help="values of a -D parameter every chosen learner takes (e.g. DRL_GAMMA16=32768,58982); "
                         "repeat for more: the grid takes every combination")
    sw.add_argument("--runs", type=positive(int), default=None, help="seeds per grid point (default: the preset's)")
    sw.add_argument("--iterations", "-n", type=positive(int), default=None,
                    help="iterations per run (default: the preset's)")
    sw.add_argument("--seed", type=non_negative_int, default=1)
    sw.add_argument("--channel", choices=experiment.CHANNELS, default="ideal")
    sw.add_argument("--out", "-o", default=os.path.join(paths.ROOT, "results"),
                    help="directory for result files (default: results/)")
    sw.add_argument("--scheduler", metavar="tcp://HOST:8786",
                    help="a running Dask scheduler (workers started with `dask worker tcp://HOST:8786`); "
                         "default: a local cluster")
    sw.add_argument("--workers", "-j", type=positive(int), default=os.cpu_count() or 1,
                    help="worker processes of the local cluster (default: one per CPU)")
    sw.add_argument("--connect-timeout", type=positive(float), default=10.0, metavar="S",
                    help="seconds to reach --scheduler (default 10)")
    sw.add_argument("--ship", choices=("auto", "paths", "bytes"), default="auto",
                    help="how builds reach the workers: auto (paths when they share this machine's files, "
                         "else the bytes), paths, bytes")
    sw.add_argument("--force", action="store_true", help="rerun runs whose result file is current")
    sw.add_argument("--quiet", "-q", action="store_true", help="no progress display")
    sw.add_argument("--json", action="store_true", help="print the summaries as JSON")
    sw.add_argument("--no-energy", action="store_true",
                    help="do not measure the Mica2 image's handler table; CPU and total energy are then null")
    sw.add_argument("--evaluate-every", type=non_negative_int, default=experiment.EVALUATE_EVERY, metavar="E",
                    help="evaluation phases after every E iterations, as lightgrid run's (0: none)")
    sw.add_argument("--evaluate-steps", type=positive(int), default=experiment.EVALUATE_STEPS, metavar="K",
                    help="iterations of an evaluation phase")
    sw.set_defaults(func=cmd_sweep)

    w = subcommand(sub, "watch", "lightgrid watch -a dvf -s 2 -n 2000 --at 0,500,1999 --png run.png",
                   help="one run drawn at chosen iterations (text, or a PNG)")
    w.add_argument("--algorithm", "-a", default="il")
    w.add_argument("--setting", "-s", default="2")
    w.add_argument("--environment", "-e", choices=experiment.ENVIRONMENTS, default="deterministic")
    w.add_argument("--rho", type=probability, default=0.2)
    w.add_argument("--iterations", "-n", type=positive(int), default=60000)
    w.add_argument("--seed", type=non_negative_int, default=1)
    w.add_argument("--channel", choices=experiment.CHANNELS, default="ideal")
    w.add_argument("--at", type=words(non_negative_int, "iteration"),
                   help="iterations to draw, comma-separated (default: a few from first to last)")
    w.add_argument("--png", help="draw into this PNG file instead of the terminal")
    w.set_defaults(func=cmd_watch)

    t = subcommand(sub, "report", "lightgrid report -o results/ --to results/report\n"
                   "  lightgrid report -o results/ --png curves.png",
                   help="tables (markdown or CSV) and a convergence plot from run summaries; with --to, every "
                        "table and figure of the thesis from runs.parquet")
    t.add_argument("--out", "-o", default=os.path.join(paths.ROOT, "results"),
                   help="the directory `lightgrid run` or `sweep` wrote to (default: results/)")
    t.add_argument("--to", metavar="DIR",
                   help="write the full report into DIR (made if need be): report.md; convergence.csv, "
                        "curves.csv, messages.csv, energy.csv, application.csv, memory.csv, rho.csv, "
                        "sensitivity.csv; convergence-, energy-, application-CONDITION.png, rho-CONDITION.png "
                        "(fully stochastic room) and sensitivity-PARAMETER-CONDITION.png; from runs.parquet, "
                        "else the result files, else the summaries (default: the terminal table only)")
    t.add_argument("--no-memory", action="store_true",
                   help="with --to: no memory table (it builds each learner and setting, if not built yet)")
    t.add_argument("--format", choices=("markdown", "csv"), default="markdown",
                   help="the terminal table's format (default: markdown)")
    t.add_argument("--png", help="also draw the runs converged against iterations into this PNG")
    t.add_argument("--energy", action="store_true",
                   help="the energy table instead: all motes' joules per learner and setting, CPU, radio, LEDs")
    t.set_defaults(func=cmd_report)

    res = subcommand(sub, "results", "lightgrid results                      # the full protocol, hours\n"
                     "  lightgrid results --runs 200 --side-runs 50   # a smaller sample, the same tables",
                     help="the thesis's protocol (every learner on Settings 1-4, rho sweep, sensitivity) as "
                          "sweeps, written up as docs/results.md with each sweep's report")
    res.add_argument("--runs", type=positive(int), default=results.MAIN_RUNS,
                     help="seeds per learner and setting in the main sweep")
    res.add_argument("--side-runs", type=positive(int), default=results.SIDE_RUNS,
                     help="seeds per point of the rho and sensitivity sweeps")
    res.add_argument("--iterations", "-n", type=positive(int), default=results.ITERATIONS,
                     help="iterations per run")
    res.add_argument("--out", "-o", default=os.path.join(paths.ROOT, "results", "protocol"),
                     help="where the sweeps keep their runs, a directory per sweep; current runs are reused")
    res.add_argument("--doc", default=os.path.join(paths.ROOT, "docs", "results.md"),
                     help="the write-up")
    res.add_argument("--figures", default=os.path.join(paths.ROOT, "docs", "results"),
                     help="each sweep's report (tables, CSV, PNG), a directory per sweep")
    res.add_argument("--write-only", action="store_true",
                     help="run nothing: write up the runs already in --out")
    res.add_argument("--workers", "-j", type=positive(int),
                     help="worker processes of the local cluster (default: one per CPU)")
    res.add_argument("--scheduler", metavar="tcp://HOST:8786", help="a running Dask scheduler, as for sweep")
    res.add_argument("--quiet", "-q", action="store_true", help="no progress display")
    res.set_defaults(func=cmd_results)

    c = subcommand(sub, "chip", "lightgrid chip --mote 1-2=apps/tests/RadioCounter/build/mica2/main.exe --seconds 10",
                   help="Mica2 firmware images on simulated chips (simavr, CC1000 model, "
                        "bit-level channel), summarised per mote")
    c.add_argument("--mote", action="append", required=True, metavar="ID[-ID]=IMAGE",
                   help="motes with node ids ID (or the range ID-ID) running IMAGE, an AVR ELF such as "
                        "apps/<App>/build/mica2/main.exe; repeat for more")
    c.add_argument("--seconds", type=positive(float), required=True, help="simulated seconds")
    c.add_argument("--topology", help="a topology file (gain/loss lines); default: all-to-all at -60 dBm")
    c.add_argument("--loss", type=probability, default=None, help="loss probability of every link")
    c.add_argument("--seed", type=non_negative_int, default=1,
                   help="seed of the channel's noise, loss, RSSI jitter and boot times")
    c.add_argument("--boot-spread", type=non_negative_float, default=None, metavar="S",
                   help="each mote boots at a random time within S seconds (default: all at once)")
    c.add_argument("--serial-dir", help="keep each mote's UART0 bytes in DIR/mote-ID.bin")
    c.add_argument("--json", action="store_true", help="print the report as JSON")
    c.set_defaults(func=cmd_chip)

    b = subcommand(sub, "bench", "lightgrid bench checkpoint", help="simulator speed: light-grid runs; events per second for 2 to 1,000 motes; "
                                     "chip: simulated seconds per wall second of mica2-net; testbed: every learner on six "
                                     "simulated Mica2s (sizes, stack, cycles, bytes, duty, period); energy: the "
                                     "packet simulator's ledger against the chip's; auth and checkpoint: what "
                                     "authentication and the learner's checkpoints cost; "
                                     "sweep: runs per second with 1 and 2 Dask workers and Dask's cost per run")
    b.add_argument("case", nargs="?", choices=("all", "lightgrid", "radio-counter", "chip", "testbed", "energy", "auth",
                                               "checkpoint", "sweep"),
                   default="all")
    b.add_argument("--seconds", type=positive(int), default=None,
                   help="simulated seconds per run (default 3600; chip: 20)")
    b.add_argument("--repeat", type=positive(int), default=5, help="runs per case (median shown)")
    b.add_argument("--iterations", type=positive(int), default=None,
                   help="testbed: iterations per learner and setting on the six simulated Mica2s (default 120)")
    b.set_defaults(func=cmd_bench)

    h = sub.add_parser("handlers", add_help=False,
                       help="a Mica2 image's handler table, measured on mica2-net (make mica2 handlers runs it)")
    h.add_argument("rest", nargs=argparse.REMAINDER)
    h.set_defaults(func=lambda a: handlers_main(a.rest))
    d = subcommand(sub, "dump", "lightgrid dump mote-1.bin --message apps/LightGrid/LightGrid.h:lightgrid_status "
                   "-o mote-1.csv", help="decode a serial capture (TEP 113 frames) to CSV or JSON")
    src = d.add_mutually_exclusive_group(required=True)
    src.add_argument("file", nargs="?", help="a capture file")
    src.add_argument("--port", help="a live serial port, e.g. /dev/ttyUSB0")
    d.add_argument("--baud", type=positive(int), default=57600)
    d.add_argument("--message", help="HEADER:STRUCT declaring the payload, decoded through nescc-mig")
    d.add_argument("--format", choices=("csv", "json"), default="csv")
    d.add_argument("--output", "-o", help="write the records here instead of to stdout")
    d.set_defaults(func=cmd_dump)
    k = subcommand(sub, "checkpoint", "avrdude -c mib510 -P /dev/ttyUSB0 -p m128 -U eeprom:r:mote3.bin:r && "
                   "lightgrid checkpoint mote3.bin",
                   help="the learner's checkpoints in a mote's EEPROM image "
                        "(avrdude -U eeprom:r:FILE:r, or mica2-net --eeprom-out)")
    k.add_argument("file", help="a 4096-byte EEPROM image")
    k.add_argument("--json", action="store_true", help="both slots' headers as JSON")
    k.set_defaults(func=cmd_checkpoint)
    return p


def handlers_main(rest):
    from drl import handlers
    handlers.main(rest)


def main(argv=None):
    # Output into a closed pipe (`lightgrid dump F | head`) ends the command
    # quietly, as it ends any Unix filter.
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    args = parser().parse_args(argv)
    try:
        args.func(args)
    except KeyboardInterrupt:
        print("\nlightgrid: interrupted", file=sys.stderr)
        sys.exit(130)
    except (simrun.RunError, dump.DumpError, experiment.ExperimentError, runner.RunnerError) as e:
        fail(str(e))
