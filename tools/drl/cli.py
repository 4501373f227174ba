"""lightgrid: the project's command line (see `lightgrid --help`)."""

import argparse
import json
import os
import sys
import tempfile

from . import bench, dump, paths, simrun, topology

RADIO_COUNTER = "tests/RadioCounter"
REPORT = (os.path.join(paths.ROOT, "apps", "tests", "RadioCounter", "RadioCounter.h"), "radio_count_report")


def fail(msg, code=2):
    print("lightgrid: error: %s" % msg, file=sys.stderr)
    sys.exit(code)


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
        res = simrun.batch(sim_dir, motes=args.motes, seconds=args.seconds, seed=args.seed,
                           channel=args.channel, loss=args.loss or None, topology=topo,
                           serial_dir=tmp, per_mote=True)
        reports = {}
        for m in range(args.motes):
            with open(os.path.join(tmp, "mote-%d.bin" % m), "rb") as f:
                records, _ = dump.decode_stream(f.read(), cls)
            reports[m] = records[-1] if records else None
    energy = {}
    for line in res["per_mote"]:
        head, rest = line.split(": ", 1)
        words = rest.split()
        energy[int(head.split()[1])] = dict(zip(words[::2], words[1::2]))
    summary = {
        "motes": args.motes, "seconds": args.seconds, "seed": args.seed, "channel": args.channel,
        "loss": args.loss, "events": int(res["events"]), "wall_seconds": float(res["wall_seconds"]),
        "tx_packets": int(res["tx_packets"]), "rx_packets": int(res["rx_packets"]),
        "rx_collided": int(res["rx_collided"]), "rx_lost": int(res["rx_lost"]),
        "energy_joules_total": float(res["energy_joules_total"]),
        "per_mote": [{"mote": m, "report": reports[m], "energy_joules": float(energy[m]["energy_j"])}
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
        print("%5d %8d %10d %8d %12d %10.3f" % (m, r["sent"], r["received"], r["send_failed"],
                                               r["last_counter"], summary["per_mote"][m]["energy_joules"]))
    print()
    print("radio: %d frames sent, %d received, %d lost to collisions, %d to link loss"
          % (summary["tx_packets"], summary["rx_packets"], summary["rx_collided"], summary["rx_lost"]))
    print("energy of all motes: %.3f J" % summary["energy_joules_total"])
    print("(mote counters are the last report each mote wrote to its serial port, every 10 s)")


def cmd_bench(args):
    bench.run(seconds=args.seconds, repeat=args.repeat)


def cmd_dump(args):
    cls = dump.message_class(args.message) if args.message else None
    if args.port:
        return dump_port(args, cls)
    try:
        with open(args.file, "rb") as f:
            data = f.read()
    except OSError as e:
        fail("%s: %s" % (args.file, e.strerror))
    records, stats = dump.decode_stream(data, cls)
    out = open(args.output, "w") if args.output else sys.stdout
    dump.write_records(records, args.format, out)
    if args.output:
        out.close()
    bad = dump.corrupt_count(stats)
    if bad:
        fail("%s: %d corrupt frame(s) dropped (%d bad CRC, %d bad escape, %d too short, "
             "%d unknown protocol); the %d good frame(s) were written"
             % (args.file, bad, stats.bad_crc, stats.bad_escape, stats.too_short,
                stats.unknown_protocol, len(records)), code=1)
    if not records:
        fail("%s: no serial frames found" % args.file, code=1)


def dump_port(args, cls):
    """Prints a JSON record a line for every good frame from a live port, until ^C."""
    try:
        import serial as pyserial
    except ImportError:
        fail("reading a port needs pyserial (run make deps)")
    from tinyos import serial as tos_serial
    try:
        port = pyserial.Serial(args.port, args.baud, timeout=0.5)
    except (OSError, ValueError) as e:
        fail("%s: %s" % (args.port, e))
    decoder = tos_serial.FrameDecoder()
    try:
        while True:
            for r in dump.records_of(decoder.feed(port.read(256)), decoder.stats, cls):
                print(json.dumps(r), flush=True)
    except KeyboardInterrupt:
        pass


class OneLineParser(argparse.ArgumentParser):
    """Usage mistakes are one line naming the problem, and exit status 2."""

    def error(self, message):
        fail("%s: %s" % (self.prog, message))


def parser():
    p = OneLineParser(prog="lightgrid", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND",
                           parser_class=OneLineParser)

    s = sub.add_parser("sim", help="simulate the radio-counter application and summarise it")
    s.add_argument("--motes", type=positive(int), default=10)
    s.add_argument("--seconds", type=positive(float), default=600.0)
    s.add_argument("--seed", type=non_negative_int, default=1)
    s.add_argument("--channel", choices=("radio", "ideal"), default="radio")
    s.add_argument("--loss", type=probability, default=0.0, help="loss probability of every link")
    s.add_argument("--topology", help="a topology file (gain/loss lines), or 'grid'")
    s.add_argument("--json", action="store_true", help="print the summary as JSON")
    s.set_defaults(func=cmd_sim)

    b = sub.add_parser("bench", help="simulator speed: events per second for 2 and 100 motes")
    b.add_argument("--seconds", type=positive(int), default=3600, help="simulated seconds per run")
    b.add_argument("--repeat", type=positive(int), default=5, help="runs per case (median shown)")
    b.set_defaults(func=cmd_bench)

    d = sub.add_parser("dump", help="decode a serial capture (TEP 113 frames) to CSV or JSON")
    src = d.add_mutually_exclusive_group(required=True)
    src.add_argument("file", nargs="?", help="a capture file")
    src.add_argument("--port", help="a live serial port, e.g. /dev/ttyUSB0")
    d.add_argument("--baud", type=positive(int), default=57600)
    d.add_argument("--message", help="HEADER:STRUCT declaring the payload, decoded through nescc-mig")
    d.add_argument("--format", choices=("csv", "json"), default="csv")
    d.add_argument("--output", "-o", help="write the records here instead of to stdout")
    d.set_defaults(func=cmd_dump)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        args.func(args)
    except (simrun.RunError, dump.DumpError) as e:
        fail(str(e))
