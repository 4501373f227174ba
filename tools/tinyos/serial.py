"""TEP 113 serial framing as TinyOS 2.1.2 puts it on the wire.

A frame is 0x7E, the escaped bytes, 0x7E; 0x7E and 0x7D inside are sent as
0x7D followed by the byte xor 0x20. The bytes are a protocol byte (0x45 data
without ack, 0x44 data with ack and a sequence byte, 0x43 ack), the dispatch
byte (0 = active message) and the packet, then CRC-16/XMODEM of all of them,
low byte first.
"""

import binascii
from dataclasses import dataclass

FLAG = 0x7E
ESCAPE = 0x7D
ESCAPE_XOR = 0x20
FLAG_BYTE = bytes([FLAG])
ESCAPE_BYTE = bytes([ESCAPE])

PROTO_ACK = 0x43
PROTO_PACKET_ACK = 0x44
PROTO_PACKET_NOACK = 0x45

DISPATCH_AM = 0x00
AM_HEADER_LEN = 7
BROADCAST = 0xFFFF
DEFAULT_GROUP = 0x22


def crc16(data, crc=0):
    """CRC-16/XMODEM: polynomial 0x1021, MSB first, initial value 0 (what
    binascii.crc_hqx computes)."""
    return binascii.crc_hqx(bytes(data), crc)


def escape(data):
    out = bytearray()
    for b in data:
        if b in (FLAG, ESCAPE):
            out += bytes((ESCAPE, b ^ ESCAPE_XOR))
        else:
            out.append(b)
    return bytes(out)


def frame(body):
    """Wraps unescaped protocol bytes (protocol byte first) with CRC and flags."""
    crc = crc16(body)
    return bytes((FLAG,)) + escape(bytes(body) + bytes((crc & 0xFF, crc >> 8))) + bytes((FLAG,))


def am_packet(am_type, payload, dest=BROADCAST, src=1, group=DEFAULT_GROUP):
    """The serial AM header (big-endian) and payload."""
    payload = bytes(payload)
    if len(payload) > 255:
        raise ValueError("payload of %d bytes exceeds the serial MTU" % len(payload))
    return bytes((dest >> 8, dest & 0xFF, src >> 8, src & 0xFF, len(payload), group, am_type)) + payload


def encode_am(am_type, payload, dest=BROADCAST, src=1, group=DEFAULT_GROUP, seq=None):
    """A whole AM frame: mote-to-PC style (0x45) or, with seq, PC-to-mote (0x44)."""
    packet = bytes((DISPATCH_AM,)) + am_packet(am_type, payload, dest, src, group)
    if seq is None:
        return frame(bytes((PROTO_PACKET_NOACK,)) + packet)
    return frame(bytes((PROTO_PACKET_ACK, seq & 0xFF)) + packet)


def encode_ack(seq):
    return frame(bytes((PROTO_ACK, seq & 0xFF)))


@dataclass
class Frame:
    protocol: int
    seq: object           # int for 0x44 and 0x43 frames, else None
    dispatch: object      # int for data frames, else None
    data: bytes           # what follows the dispatch byte
    offset: int = 0       # where the opening flag was in the stream


@dataclass
class AMPacket:
    dest: int
    src: int
    length: int
    group: int
    type: int
    payload: bytes


@dataclass
class DecoderStats:
    frames: int = 0
    bad_crc: int = 0
    too_short: int = 0
    bad_escape: int = 0
    unknown_protocol: int = 0
    bytes_skipped: int = 0     # outside any frame, while resynchronising
    truncated: int = 0         # a frame the stream ended inside


class FrameDecoder:
    """Turns a byte stream into frames. A corrupt frame (bad CRC, an escape
    with nothing after it, too short, unknown protocol) is counted and dropped; decoding resumes at the
    next flag, so one bad byte costs at most the frame it is in. Fed in
    pieces of any size, it decodes what a whole stream would give; the
    scanning, unescaping and CRC run in C (bytes.find, binascii), so a
    capture decodes at tens of MB/s. A frame still open when the stream
    ends is counted by finish()."""

    def __init__(self):
        self.stats = DecoderStats()
        self._raw = bytearray()    # the open frame's bytes since its flag, still escaped
        self._in_frame = False
        self._pos = 0
        self._start = 0

    def feed(self, data):
        data = bytes(data)
        parts = data.split(FLAG_BYTE)
        base = self._pos
        self._pos += len(data)
        if len(parts) == 1:              # no flag: all of it continues what was open
            if self._in_frame:
                self._raw += data
            else:
                self.stats.bytes_skipped += len(data)
            return []
        frames = []
        if self._in_frame:
            self._raw += parts[0]
            # An escape alone is a frame too: a corrupt one, counted.
            if self._raw:
                f = self._finish(bytes(self._raw), self._start)
                if f is not None:
                    frames.append(f)
        else:
            self.stats.bytes_skipped += len(parts[0])
        at = base + len(parts[0])        # the flag before each part
        for raw in parts[1:-1]:
            if raw:
                f = self._finish(raw, at)
                if f is not None:
                    frames.append(f)
            at += len(raw) + 1
        self._in_frame = True
        self._start = at
        self._raw = bytearray(parts[-1])
        return frames

    def finish(self):
        """The stream has ended: a frame opened and never closed (a capture
        cut short) is counted as truncated; returns whether there was one."""
        cut = self._in_frame and bool(self._raw)
        if cut:
            self.stats.truncated += 1
        self._in_frame = False
        self._raw = bytearray()
        return cut

    @staticmethod
    def _unescape(raw):
        if ESCAPE_BYTE not in raw:
            return raw
        out, k = bytearray(), 0
        while True:
            e = raw.find(ESCAPE_BYTE, k)
            if e < 0:
                out += raw[k:]
                return bytes(out)
            if e + 1 == len(raw):
                return None
            out += raw[k:e]
            out.append(raw[e + 1] ^ ESCAPE_XOR)
            k = e + 2

    def _finish(self, raw, start):
        body = self._unescape(raw)
        if body is None:
            self.stats.bad_escape += 1
            return None
        if len(body) < 3:
            self.stats.too_short += 1
            return None
        if binascii.crc_hqx(body[:-2], 0) != body[-2] | (body[-1] << 8):
            self.stats.bad_crc += 1
            return None
        body = body[:-2]
        proto = body[0]
        if proto == PROTO_ACK and len(body) == 2:
            f = Frame(proto, body[1], None, b"", start)
        elif proto == PROTO_PACKET_NOACK and len(body) >= 2:
            f = Frame(proto, None, body[1], body[2:], start)
        elif proto == PROTO_PACKET_ACK and len(body) >= 3:
            f = Frame(proto, body[1], body[2], body[3:], start)
        elif proto in (PROTO_ACK, PROTO_PACKET_NOACK, PROTO_PACKET_ACK):
            self.stats.too_short += 1
            return None
        else:
            self.stats.unknown_protocol += 1
            return None
        self.stats.frames += 1
        return f


def decode_frames(data):
    """All good frames in a byte string, and the decoder's counts (a frame
    the string ends inside is counted as truncated)."""
    d = FrameDecoder()
    frames = d.feed(data)
    d.finish()
    return frames, d.stats


def holds_am_packet(f):
    """Whether data frame f holds one whole AM packet, the test parse_am
    makes, without building it (for readers that go through thousands)."""
    d = f.data
    return f.dispatch == DISPATCH_AM and len(d) >= AM_HEADER_LEN and d[4] == len(d) - AM_HEADER_LEN


def parse_am(f):
    """The AM packet in a data frame, or ValueError naming what is wrong."""
    if f.dispatch != DISPATCH_AM:
        raise ValueError("dispatch byte 0x%02x is not an active message" % (f.dispatch or 0))
    if len(f.data) < AM_HEADER_LEN:
        raise ValueError("AM header needs %d bytes, frame has %d" % (AM_HEADER_LEN, len(f.data)))
    d = f.data
    length = d[4]
    payload = d[AM_HEADER_LEN:]
    if length != len(payload):
        raise ValueError("AM length field says %d bytes, payload has %d" % (length, len(payload)))
    return AMPacket((d[0] << 8) | d[1], (d[2] << 8) | d[3], length, d[5], d[6], bytes(payload))
