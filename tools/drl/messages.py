"""Message decoders derived from the nx_struct declarations themselves.

nescc-mig reads the header that declares a message and writes a Python class
(on top of tinyos.message.Message); nothing here copies an offset by hand.
Generated classes are cached under build/mig/ and rebuilt when the header
changes.
"""

import functools
import hashlib
import importlib.util
import os
import struct
import subprocess

from . import paths

# nx_structs have one layout on every target; mig only needs a host to parse with.
HOST_MACHINE = ("pcc_bitfield_type_matters=true word_size=8 pointer=8,8 float=4,4 double=8,8 "
                "long_double=16,16 short=2,2 int=4,4 long=8,8 long_long=8,8 int1248_align=1,2,4,8 "
                "wchar_size_size=4,8 char_wchar_signed=true,true empty_field_boundary=8 "
                "structure_size_boundary=8")


class MessageError(RuntimeError):
    pass


def _class_name(struct):
    return "".join(part.capitalize() for part in struct.split("_"))


def load(header, struct, include_dirs=()):
    """The mig class for `nx_struct struct` declared in `header`."""
    header = os.path.abspath(header)
    with open(header, "rb") as f:
        digest = hashlib.sha1(f.read() + struct.encode()).hexdigest()[:12]
    name = _class_name(struct)
    out_dir = os.path.join(paths.BUILD, "mig")
    out = os.path.join(out_dir, "%s_%s.py" % (name, digest))
    if not os.path.exists(out):
        os.makedirs(out_dir, exist_ok=True)
        cmd = [os.path.join(paths.TOOLCHAIN_BIN, "nescc-mig"), "python",
               "-python-classname=" + name, "-fnesc-target=env",
               "-include", os.path.join(paths.ROOT, "tossim", "core", "nesc_host_fix.h"),
               "-I" + os.path.join(paths.ROOT, "tos", "types")]
        cmd += ["-I" + d for d in include_dirs]
        tmp = "%s.%d.tmp" % (out, os.getpid())     # another process may be generating it too
        cmd += [header, struct, "-o", tmp]
        env = dict(os.environ, NESC_MACHINE=HOST_MACHINE)
        done = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if done.returncode != 0 or not os.path.exists(tmp):
            raise MessageError("nescc-mig could not read nx_struct %s from %s: %s"
                               % (struct, header, done.stderr.strip() or "no output"))
        os.replace(tmp, out)
    tools = os.path.dirname(os.path.dirname(__file__))
    import sys
    if tools not in sys.path:
        sys.path.insert(0, tools)
    spec = importlib.util.spec_from_file_location("mig_" + name + "_" + digest, out)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


def fields(cls):
    """The scalar fields of a mig class, in declaration (offset) order."""
    return list(_fields(cls))


@functools.lru_cache(maxsize=None)
def _fields(cls):
    names = [n[len("offsetBits_"):] for n in dir(cls) if n.startswith("offsetBits_")]
    probe = cls()
    scalar = [n for n in names if not getattr(probe, "isArray_" + n)()]
    return tuple(sorted(scalar, key=lambda n: getattr(probe, "offsetBits_" + n)()))


def decode(cls, payload):
    """A dict of the message's scalar fields, or MessageError if it is short."""
    size = cls().data_length
    if len(payload) != size:
        raise MessageError("%s is %d bytes, payload has %d" % (cls.__name__, size, len(payload)))
    msg = cls(data=bytes(payload))
    return {n: getattr(msg, "get_" + n)() for n in fields(cls)}


@functools.lru_cache(maxsize=None)
def decoder(cls):
    """decode() for one class, fast: one struct.unpack when every scalar
    field is a whole big-endian integer of 1, 2, 4 or 8 bytes (nx_uint*,
    nx_int*), as the project's reports are; decode() itself otherwise.
    Its .unpack(payload) gives the values alone, in fields() order."""
    size = cls().data_length
    names = fields(cls)
    ones = cls(data=b"\xff" * size)       # a signed field reads -1, an unsigned one its maximum
    fmt, at = ">", 0
    for n in names:
        bits, offset = getattr(ones, "sizeBits_" + n)(), getattr(ones, "offsetBits_" + n)()
        if offset % 8 or bits not in (8, 16, 32, 64) or offset // 8 < at:
            def slow(payload):
                return decode(cls, payload)
            slow.unpack = lambda payload: tuple(decode(cls, payload).values())
            return slow
        fmt += "x" * (offset // 8 - at) + {8: "b", 16: "h", 32: "i", 64: "q"}[bits]
        if getattr(ones, "get_" + n)() >= 0:
            fmt = fmt[:-1] + fmt[-1].upper()
        at = offset // 8 + bits // 8
    layout = struct.Struct(fmt + "x" * (size - at))

    def fast(payload):
        if len(payload) != size:
            raise MessageError("%s is %d bytes, payload has %d" % (cls.__name__, size, len(payload)))
        return dict(zip(names, layout.unpack(payload)))
    fast.unpack = layout.unpack
    return fast
