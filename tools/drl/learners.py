"""The learners, as their directories of lib/drl/ declare them.

A learner is a directory of lib/drl/ with a LearnerC.nc; its LearnerConfig.h
says what the tools need to know of it (lib/drl/README.md):
    DRL_NAME           the directory's name, as DRL= and -a take it
    DRL_ORDER          its place in tables and plots (1, 2, ...)
    DRL_TITLE          its name there
    DRL_VALUE_TABLES   its learnt int16 fixed-point tables, "Component.variable ..."
    DRL_OTHER_TABLES   its other learnt tables (counters, policies)
    DRL_MESSAGES       its messages per iteration, "kind:count ...", a count being
                       one of COUNTS (what it means is the test's oracle,
                       tests/test_learners.py); each kind is numbered by a
                       DRL_KIND_<KIND> define, there or in a lib/drl header
                       it includes (the number its serial reports give)
    DRL_MICA2          1 if it runs on a Mica2, 0 if not
    DRL_STUDIES        the sensitivity studies it takes part in, "study:PARAMETER ...",
                       a study being one of STUDIES, PARAMETER the -D name its build
                       uses for it (a learner whose build ignores one leaves it out);
                       the parameter's default is the `#ifndef` guarded #define of it
                       in LearnerConfig.h, else in lib/drl/Drl.h
Every list of learners the tools and tests use comes from here."""

import collections
import functools
import os
import re

from . import paths

LIB = os.path.join(paths.ROOT, "lib", "drl")

Learner = collections.namedtuple("Learner", "name order title value_tables other_tables messages mica2 studies kinds "
                                                 "defaults")
# Messages per iteration of one kind: one per mote, per mote with a neighbour,
# per mote but one, one in all; per mote that sends a VE table up, per mote in
# another's VE scope.
COUNTS = ("motes", "linked", "others", "one", "ve_senders", "ve_scoped")
# The thesis's sensitivity studies (report.STUDIES says their values).
STUDIES = ("gamma", "alpha", "epsilon")

_DEFINE = re.compile(r'^#define\s+(DRL_NAME|DRL_ORDER|DRL_TITLE|DRL_VALUE_TABLES|DRL_OTHER_TABLES|DRL_MESSAGES|DRL_MICA2|DRL_STUDIES)'
                     r'\s+(?:"([^"]*)"|(\d+))\s*$', re.M)
_FIELDS = ("DRL_NAME", "DRL_ORDER", "DRL_TITLE", "DRL_VALUE_TABLES", "DRL_OTHER_TABLES", "DRL_MESSAGES",
           "DRL_MICA2", "DRL_STUDIES")
_PARAMETER = re.compile(r"^[A-Z][A-Z0-9_]*$")
_TABLE = re.compile(r"^[A-Za-z_]\w*\.[A-Za-z_]\w*$")


class LearnerError(RuntimeError):
    pass


def _tables(path, text):
    names = text.split()
    for n in names:
        if not _TABLE.match(n):
            raise LearnerError("%s: table '%s' is not Component.variable" % (path, n))
    return tuple(names)


def _messages(path, text):
    found = {}
    for word in text.split():
        kind, _, count = word.partition(":")
        if not kind or count not in COUNTS:
            raise LearnerError("%s: DRL_MESSAGES entry '%s' is not kind:count with a count among %s"
                               % (path, word, ", ".join(COUNTS)))
        found[kind] = count
    return found


_KIND = re.compile(r"^#define\s+DRL_KIND_(\w+)\s+(\d+)\s*$", re.M)
_INCLUDE = re.compile(r'^#include\s+"(\w+\.h)"', re.M)


def _kinds(path, text, messages):
    """{kind number: name} from the DRL_KIND_ defines of the config and of
    the lib/drl headers it includes (and they include)."""
    seen, todo = set(), [text]
    found = {}
    while todo:
        t = todo.pop()
        for name, number in _KIND.findall(t):
            found[int(number)] = name.lower()
        for header in _INCLUDE.findall(t):
            included = os.path.join(LIB, header)
            if header not in seen and os.path.isfile(included):
                seen.add(header)
                with open(included) as f:
                    todo.append(f.read())
    unnumbered = [k for k in messages if k not in found.values()]
    if unnumbered:
        raise LearnerError("%s: DRL_MESSAGES kind %s has no DRL_KIND_%s number" % (path, unnumbered[0],
                                                                                    unnumbered[0].upper()))
    return found


def _studies(path, text):
    found = {}
    for word in text.split():
        study, _, name = word.partition(":")
        if study not in STUDIES or not _PARAMETER.match(name):
            raise LearnerError("%s: DRL_STUDIES entry '%s' is not study:PARAMETER with a study among %s"
                               % (path, word, ", ".join(STUDIES)))
        found[study] = name
    return found


# A -D parameter's default: `#ifndef NAME` then `#define NAME value` (a header
# guard, defined to nothing, is not one).
GUARDED_DEFINE = re.compile(r"^[ \t]*#[ \t]*ifndef[ \t]+([A-Z][A-Z0-9_]*)[ \t]*\n"
                            r"[ \t]*#[ \t]*define[ \t]+\1[ \t]+([^/\s].*?)[ \t]*$", re.M)


def _guarded_default(name, text):
    """The value of `#ifndef NAME / #define NAME value` in text, or None."""
    return dict(GUARDED_DEFINE.findall(text)).get(name)


def _defaults(path, text, studies):
    """{study: the default value of its parameter}: what a build without -D
    compiles, so that a sensitivity study knows which of its points is the
    learner's default build."""
    with open(os.path.join(LIB, "Drl.h")) as f:
        common = f.read()
    found = {}
    for study, name in studies.items():
        value = _guarded_default(name, text)
        if len(re.findall(r"^#define\s+%s\s" % name, text, re.M)) > (value is not None):
            raise LearnerError("%s: DRL_STUDIES names %s, which it #defines without an #ifndef guard, so a -D "
                               "of it cannot take effect" % (path, name))
        if value is None:
            value = _guarded_default(name, common)
        if value is None:
            raise LearnerError("%s: DRL_STUDIES names %s, but neither it nor lib/drl/Drl.h gives it an #ifndef "
                               "guarded default" % (path, name))
        if not re.match(r"^\d+[UL]*$", value):
            raise LearnerError("%s: the default of %s is '%s', not an integer literal" % (path, name, value))
        found[study] = int(value.rstrip("UL"))
    return found


def _read(directory):
    path = os.path.join(LIB, directory, "LearnerConfig.h")
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise LearnerError("lib/drl/%s has a LearnerC.nc but no readable LearnerConfig.h (%s)"
                           % (directory, e.strerror))
    found = {m.group(1): m.group(2) if m.group(2) is not None else m.group(3) for m in _DEFINE.finditer(text)}
    missing = [f for f in _FIELDS if f not in found]
    if missing:
        raise LearnerError("%s does not define %s (lib/drl/README.md says what each means)"
                           % (path, ", ".join(missing)))
    if found["DRL_NAME"] != directory:
        raise LearnerError("%s: DRL_NAME is \"%s\", not its directory's name \"%s\""
                           % (path, found["DRL_NAME"], directory))
    if not found["DRL_VALUE_TABLES"].split():
        raise LearnerError("%s: DRL_VALUE_TABLES names no table" % path)
    messages = _messages(path, found["DRL_MESSAGES"])
    studies = _studies(path, found["DRL_STUDIES"])
    return Learner(directory, int(found["DRL_ORDER"]), found["DRL_TITLE"],
                   _tables(path, found["DRL_VALUE_TABLES"]), _tables(path, found["DRL_OTHER_TABLES"]),
                   messages, found["DRL_MICA2"] == "1", studies,
                   _kinds(path, text, messages), _defaults(path, text, studies))


@functools.lru_cache(maxsize=None)
def all_learners():
    """Every learner, in DRL_ORDER."""
    found = [_read(d) for d in sorted(os.listdir(LIB)) if os.path.isfile(os.path.join(LIB, d, "LearnerC.nc"))]
    orders = collections.Counter(l.order for l in found)
    twice = sorted(l.name for l in found if orders[l.order] > 1)
    if twice:
        raise LearnerError("lib/drl: %s share a DRL_ORDER" % ", ".join(twice))
    return tuple(sorted(found, key=lambda l: l.order))


def names():
    return [l.name for l in all_learners()]


def on_mica2():
    return [l.name for l in all_learners() if l.mica2]


def get(name):
    for l in all_learners():
        if l.name == name:
            return l
    raise LearnerError("no learner '%s' (known: %s)" % (name, ", ".join(names())))


def rank(name):
    """A sort key that puts learners in DRL_ORDER and anything else after them."""
    for l in all_learners():
        if l.name == name:
            return (l.order, name)
    return (1 << 30, name)
