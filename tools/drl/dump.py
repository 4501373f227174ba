"""Reading serial dumps: a file captured from a mote (or written by the
simulator), or a live port, decoded frame by frame into messages whose
fields come from the nx_struct that declares them (through nescc-mig)."""

import json
import os

from tinyos import serial

from . import messages


class DumpError(RuntimeError):
    pass


def message_class(spec):
    """HEADER:STRUCT, e.g. apps/tests/RadioCounter/RadioCounter.h:radio_count_report."""
    header, sep, struct = spec.rpartition(":")
    if not sep or not header or not struct:
        raise DumpError("--message needs HEADER:STRUCT, not '%s'" % spec)
    if not os.path.isfile(header):
        raise DumpError("--message: no header file '%s'" % header)
    try:
        return messages.load(header, struct, include_dirs=[os.path.dirname(os.path.abspath(header))])
    except messages.MessageError as e:
        raise DumpError(str(e))


def record(frame, cls=None):
    """The record of one data frame; ValueError if it holds no AM packet.
    A payload of another AM type than cls's is kept raw, as hex. "src" and
    "group" are the header's as the app left them: the serial stack does not
    stamp them (TinyOS 2.1.2), so the mote a frame came from is the capture's
    (mote-ID.bin, one port) or a field of the app's payload, not "src"."""
    am = serial.parse_am(frame)
    rec = {"offset": frame.offset, "src": am.src, "dest": am.dest, "group": am.group,
           "am_type": am.type}
    if cls is not None and am.type == cls.get_amType():
        try:
            rec.update(messages.decode(cls, am.payload))
            return rec
        except messages.MessageError:
            pass
    rec["payload"] = am.payload.hex()
    return rec


def records_of(frames, stats, cls=None):
    """Records for the good AM frames among `frames`; a data frame without a
    whole AM packet is counted in stats as too short."""
    records = []
    for f in frames:
        if f.protocol == serial.PROTO_ACK:
            continue
        try:
            records.append(record(f, cls))
        except ValueError:
            stats.too_short += 1
    return records


def decode_stream(data, cls=None):
    """Records for every good AM frame in a byte string, and the decoder's counts."""
    frames, stats = serial.decode_frames(data)
    return records_of(frames, stats, cls), stats


def corrupt_count(stats):
    return stats.bad_crc + stats.bad_escape + stats.too_short + stats.unknown_protocol


def write_records(records, fmt, out):
    if fmt == "json":
        json.dump(records, out, indent=1)
        out.write("\n")
        return
    keys = []
    for r in records:
        keys += [k for k in r if k not in keys]
    out.write(",".join(keys) + "\n")
    for r in records:
        out.write(",".join(str(r.get(k, "")) for k in keys) + "\n")
