"""Reading serial dumps: a file captured from a mote (or written by the
simulator), or a live port, decoded frame by frame into messages whose
fields come from the nx_struct that declares them (through nescc-mig)."""

import csv
import json
import operator
import os
import struct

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


CHUNK = 1 << 20                  # bytes read from a capture at a time
HEADER_FIELDS = ["offset", "src", "dest", "group", "am_type"]


def record(frame, cls=None, decode=None):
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
            rec.update((decode or (lambda p: messages.decode(cls, p)))(am.payload))
            return rec
        except messages.MessageError:
            pass
    rec["payload"] = am.payload.hex()
    return rec


def records_of(frames, stats, cls=None, decode=None):
    """Records for the good AM frames among `frames`; a data frame without a
    whole AM packet is counted in stats as too short."""
    records = []
    for f in frames:
        if f.protocol == serial.PROTO_ACK:
            continue
        try:
            records.append(record(f, cls, decode))
        except ValueError:
            stats.too_short += 1
    return records


def read_records(f, decoder, cls=None):
    """The records of a capture read from binary file f a chunk at a time
    (a generator: memory stays constant whatever the capture's size); the
    decoder's stats count what was dropped, a frame cut off by the end of
    the capture included."""
    decode = messages.decoder(cls) if cls is not None else None
    while True:
        data = f.read(CHUNK)
        if not data:
            decoder.finish()
            return
        yield from records_of(decoder.feed(data), decoder.stats, cls, decode)


def decode_stream(data, cls=None):
    """Records for every good AM frame in a byte string, and the decoder's counts."""
    frames, stats = serial.decode_frames(data)
    return records_of(frames, stats, cls, messages.decoder(cls) if cls is not None else None), stats


_AM_HEADER = struct.Struct(">HHBBB")     # dest, src, length, group, type


def read_rows(f, decoder, cls=None):
    """CSV rows (tuples in RecordWriter's columns) of a capture read a chunk
    at a time: what read_records() gives, without a dict per record (the
    way a 100 MB capture is read at speed)."""
    fields = messages.fields(cls) if cls is not None else []
    blanks = ("",) * len(fields)
    am_type = cls.get_amType() if cls is not None else None
    size = cls().data_length if cls is not None else None
    unpack = messages.decoder(cls).unpack if cls is not None else None
    while True:
        data = f.read(CHUNK)
        if not data:
            decoder.finish()
            return
        rows = []
        for fr in decoder.feed(data):
            if fr.protocol == serial.PROTO_ACK:
                continue
            if not serial.holds_am_packet(fr):
                decoder.stats.too_short += 1
                continue
            d = fr.data
            dest, src, _, group, kind = _AM_HEADER.unpack_from(d)
            payload = d[serial.AM_HEADER_LEN:]
            if kind == am_type and len(payload) == size:
                rows.append((fr.offset, src, dest, group, kind) + unpack(payload) + ("",))
            else:
                rows.append((fr.offset, src, dest, group, kind) + blanks + (payload.hex(),))
        yield rows


def corrupt_count(stats):
    return stats.bad_crc + stats.bad_escape + stats.too_short + stats.unknown_protocol + stats.truncated


def corrupt_summary(stats):
    return ("%d corrupt frame(s) dropped (%d bad CRC, %d bad escape, %d too short, %d unknown protocol, "
            "%d cut off by the end)" % (corrupt_count(stats), stats.bad_crc, stats.bad_escape, stats.too_short,
                                        stats.unknown_protocol, stats.truncated))


class RecordWriter:
    """Records written as they come. CSV (the csv module): the AM header's
    columns, the message's fields, then `payload`, the raw bytes of frames
    of other AM types. JSON: an array, or with lines=True (a live port, that
    never ends) one object a line."""

    def __init__(self, out, fmt, cls=None, lines=False):
        self.out, self.fmt, self.lines, self.count = out, fmt, lines, 0
        if fmt == "csv":
            fields = messages.fields(cls) if cls is not None else []
            self.csv = csv.writer(out, lineterminator="\n")
            self.csv.writerow(HEADER_FIELDS + fields + ["payload"])
            self.decoded = operator.itemgetter(*(HEADER_FIELDS + fields))
            self.raw = operator.itemgetter(*HEADER_FIELDS)
            self.blanks = ("",) * len(fields)
        elif not lines:
            out.write("[")

    def write(self, rec):
        if self.fmt == "csv":
            if "payload" in rec:
                self.csv.writerow(self.raw(rec) + self.blanks + (rec["payload"],))
            else:
                self.csv.writerow(self.decoded(rec) + ("",))
        elif self.lines:
            self.out.write(json.dumps(rec) + "\n")
        else:
            self.out.write(("\n " if self.count == 0 else ",\n ") + json.dumps(rec))
        self.count += 1

    def close(self):
        if self.fmt == "json" and not self.lines:
            self.out.write("\n]\n" if self.count else "]\n")
