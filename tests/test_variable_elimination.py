"""lib/drl/ve: variable elimination for Coordinated Q-learning.

tests/c/ve_check.c runs the planner (ve_plan.c) and the per-agent runtime
(VariableElimination.h) as the motes would, one struct per mote and messages
copied between them, and brute force over every joint action. These tests
hold VE against brute force on graph shapes with wide and with tied payoffs,
check the plans against an elimination written here from the definitions,
check single elimination steps against a model of their contract, and compile
the runtime and a generated plan header for the mote.
"""
import itertools
import os
import random
import re
import shutil
import subprocess

import pytest

from mica2_helpers import run_make

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
VE = os.path.join(ROOT, "lib", "drl", "ve")
DRIVER = os.path.join(ROOT, "tests", "c", "ve_check.c")
PLANNER = os.path.join(VE, "ve_plan.c")
HOST_FLAGS = ["-std=c99", "-O1", "-Wall", "-Wextra", "-Wconversion", "-pedantic", "-Werror"]
UBSAN = ["-fsanitize=undefined", "-fno-sanitize-recover=all"]
NO_AGENT = 0xFF


def edges_graph(n, edges):
    adj = [0] * n
    for i, j in edges:
        adj[i] |= 1 << j
        adj[j] |= 1 << i
    return n, adj


def complete(n):
    return edges_graph(n, itertools.combinations(range(n), 2))


SHAPES = {
    "path5": edges_graph(5, [(0, 1), (1, 2), (2, 3), (3, 4)]),
    "star5": edges_graph(5, [(2, 0), (2, 1), (2, 3), (2, 4)]),
    "tree7": edges_graph(7, [(0, 1), (0, 2), (1, 3), (1, 4), (2, 5), (5, 6)]),
    "cycle5": edges_graph(5, [(0, 1), (1, 2), (2, 3), (3, 4), (4, 0)]),
    "K4": complete(4),
    "K5": complete(5),
    "grid2x3": edges_graph(6, [(0, 1), (1, 2), (3, 4), (4, 5), (0, 3), (1, 4), (2, 5)]),
    # a triangle {0,3,5}, a path 1-4-6 and agent 2 alone, ids interleaved
    "disconnected": edges_graph(7, [(0, 3), (3, 5), (5, 0), (1, 4), (4, 6)]),
    "n1": (1, [0]),
    "n2": edges_graph(2, [(0, 1)]),
    "ladder8": edges_graph(8, [(0, 1), (1, 2), (2, 3), (4, 5), (5, 6), (6, 7),
                               (0, 4), (1, 5), (2, 6), (3, 7)]),
    "K8": complete(8),
}

WIDTHS = {"path5": 1, "star5": 1, "tree7": 1, "cycle5": 2, "K4": 3, "K5": 4, "K8": 7,
          "grid2x3": 2, "ladder8": 2, "disconnected": 2, "n1": 0, "n2": 1}


def edge_list(n, adj):
    return [(i, j) for i in range(n) for j in range(i + 1, n) if adj[i] >> j & 1]


def graph_text(n, adj):
    return " ".join(str(x) for x in [n] + list(adj)) + "\n"


def wide_range(n, adj):
    """Spread as widely as possible while no sum of terms can saturate int16,
    so VE is exact and ties are practically absent."""
    return min(2000, 32767 // (n + len(edge_list(n, adj))))


def build(tmp_path_factory, name, *defines):
    exe = str(tmp_path_factory.mktemp(name) / "ve_check")
    cmd = (["gcc"] + HOST_FLAGS + UBSAN + ["-I", VE] + ["-D" + d for d in defines] +
           [DRIVER, PLANNER, "-o", exe])
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    return exe


def runner(exe):
    def run(*args, stdin="", ok=True):
        res = subprocess.run([exe] + [str(a) for a in args], input=stdin,
                             capture_output=True, text=True)
        if ok:
            assert res.returncode == 0 and not res.stderr, (args, res.stderr)
        return res
    return run


@pytest.fixture(scope="module")
def vec(tmp_path_factory):
    """Driver with tables big enough for any plan of 8 agents (3^7)."""
    return runner(build(tmp_path_factory, "ve_big", "VE_MAX_TABLE=2187"))


@pytest.fixture(scope="module")
def vec_default(tmp_path_factory):
    """Driver with the runtime's defaults: 3 actions, VE_MAX_TABLE 27."""
    return runner(build(tmp_path_factory, "ve_default"))


@pytest.fixture(scope="module")
def vec2(tmp_path_factory):
    """Driver built for two actions."""
    return runner(build(tmp_path_factory, "ve_a2", "VE_ACTIONS=2", "VE_MAX_TABLE=128"))


def result_rows(text):
    rows = []
    for line in text.splitlines():
        ve_joint, ve_val, ve_joint_val, bf_joint, bf_val, count = map(int, line.split())
        rows.append(dict(ve_joint=ve_joint, ve_val=ve_val, ve_joint_val=ve_joint_val,
                         bf_joint=bf_joint, bf_val=bf_val, count=count))
    return rows


def decode(idx, n, a=3):
    return [idx // a ** i % a for i in range(n)]


# ---- VE against brute force ----

@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_ve_finds_the_brute_force_argmax_with_wide_payoffs(vec, shape):
    n, adj = SHAPES[shape]
    r = wide_range(n, adj)
    count = 60
    seed = 1000 + sorted(SHAPES).index(shape)
    rows = result_rows(vec("random", seed, count, -r, r, stdin=graph_text(n, adj)).stdout)
    assert len(rows) == count
    tied = [row for row in rows if row["count"] > 1]
    assert len(tied) <= count // 20, tied  # "practically absent"
    for row in rows:
        assert row["ve_val"] == row["ve_joint_val"] == row["bf_val"], row
        if row["count"] == 1:
            assert row["ve_joint"] == row["bf_joint"], row


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_ve_attains_the_maximum_when_payoffs_tie(vec, shape):
    n, adj = SHAPES[shape]
    rows = result_rows(vec("random", 7 + len(shape), 100, 0, 1, stdin=graph_text(n, adj)).stdout)
    assert sum(row["count"] > 1 for row in rows) > 50  # the ties really are there
    for row in rows:
        assert row["ve_val"] == row["ve_joint_val"] == row["bf_val"], row


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_all_equal_payoffs_give_every_agent_its_lowest_action(vec, shape):
    n, adj = SHAPES[shape]
    rows = result_rows(vec("random", 3, 2, 5, 5, stdin=graph_text(n, adj)).stdout)
    assert [row["ve_joint"] for row in rows] == [0, 0]


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_two_actions(vec2, shape):
    n, adj = SHAPES[shape]
    r = wide_range(n, adj)
    rows = result_rows(vec2("random", 55, 50, -r, r, stdin=graph_text(n, adj)).stdout)
    for row in rows:
        assert row["ve_val"] == row["ve_joint_val"] == row["bf_val"], row
        if row["count"] == 1:
            assert row["ve_joint"] == row["bf_joint"], row
    rows = result_rows(vec2("random", 56, 50, 0, 1, stdin=graph_text(n, adj)).stdout)
    for row in rows:
        assert row["ve_val"] == row["ve_joint_val"] == row["bf_val"], row


def python_brute_force(n, adj, unary, pair):
    best = None
    for idx in range(3 ** n):
        a = decode(idx, n)
        v = sum(unary[i][a[i]] for i in range(n))
        v += sum(pair[e][a[e[0]]][a[e[1]]] for e in edge_list(n, adj))
        if best is None or v > best[1]:
            best = (idx, v)
    return best


def test_driver_brute_force_and_input_format_against_python(vec):
    """Tables written here, brute force done here: checks the driver's own
    brute force and the problem format, not only VE against the driver."""
    rnd = random.Random(5)
    text, expect = "", []
    for shape in ("path5", "star5", "cycle5", "K4", "K5", "n1", "n2", "grid2x3"):
        n, adj = SHAPES[shape]
        for _ in range(8):
            unary = [[rnd.randint(-2000, 2000) for _ in range(3)] for _ in range(n)]
            pair = {e: [[rnd.randint(-2000, 2000) for _ in range(3)] for _ in range(3)]
                    for e in edge_list(n, adj)}
            text += graph_text(n, adj)
            text += " ".join(str(v) for row in unary for v in row) + "\n"
            for e in edge_list(n, adj):
                text += " ".join(str(v) for row in pair[e] for v in row) + "\n"
            expect.append(python_brute_force(n, adj, unary, pair))
    rows = result_rows(vec("solve", stdin=text).stdout)
    assert [(r["bf_joint"], r["bf_val"]) for r in rows] == expect
    assert [(r["ve_joint"], r["ve_val"]) for r in rows] == expect


def test_default_table_size_fits_width_3_and_refuses_k5(vec_default):
    for shape in ("path5", "cycle5", "K4", "grid2x3", "disconnected"):
        n, adj = SHAPES[shape]
        rows = result_rows(vec_default("random", 9, 20, -1000, 1000,
                                       stdin=graph_text(n, adj)).stdout)
        assert all(r["ve_val"] == r["bf_val"] for r in rows)
    n, adj = SHAPES["K5"]
    res = vec_default("random", 9, 1, -10, 10, stdin=graph_text(n, adj), ok=False)
    assert res.returncode == 3 and "needs 81 table entries, VE_MAX_TABLE is 27" in res.stderr


# ---- planner ----

def bits(m):
    return [i for i in range(8) if m >> i & 1]


def components(n, adj):
    seen, comps = set(), []
    for s in range(n):
        if s in seen:
            continue
        comp, todo = {s}, [s]
        while todo:
            v = todo.pop()
            for u in bits(adj[v]):
                if u not in comp:
                    comp.add(u)
                    todo.append(u)
        seen |= comp
        comps.append(comp)
    return comps


def reference_order(n, adj):
    """Min-fill, ties by fewest remaining neighbours then lowest id, one
    component after another in order of lowest id."""
    g = {v: set(bits(adj[v])) for v in range(n)}
    order = []
    for comp in components(n, adj):
        left = set(comp)
        while left:
            def key(v):
                nb = g[v]
                fill = sum(1 for a, b in itertools.combinations(sorted(nb), 2) if b not in g[a])
                return (fill, len(nb), v)
            v = min(left, key=key)
            for a in g[v]:
                g[a] |= g[v] - {a}
                g[a].discard(v)
            g[v] = set()
            left.remove(v)
            order.append(v)
    return order


def bucket_scopes(n, adj, order):
    """Bucket elimination on factor scopes: each agent's message ranges over
    the union of the factors in its bucket, minus itself."""
    factors = [{i} for i in range(n)] + [set(e) for e in edge_list(n, adj)]
    scope = {}
    for v in order:
        bucket = [f for f in factors if v in f]
        factors = [f for f in factors if v not in f]
        s = set().union(*bucket) - {v}
        scope[v] = s
        factors.append(s)
    return scope


def parse_plans(text):
    plans, cur = [], None
    for line in text.splitlines():
        key, *vals = line.split()
        vals = [int(v) for v in vals]
        if key == "rc":
            cur = {"rc": vals[0]}
            plans.append(cur)
        else:
            cur[key] = vals if key in ("order", "position", "scope", "recipient", "senders",
                                       "owned", "component") else vals[0]
    return plans


def check_plan(n, adj, plan):
    order = plan["order"]
    assert sorted(order) == list(range(n))
    assert all(plan["position"][v] == k for k, v in enumerate(order))
    assert order == reference_order(n, adj)
    pos = plan["position"]
    ref_scope = bucket_scopes(n, adj, order)
    for i in range(n):
        scope = set(bits(plan["scope"][i]))
        assert scope == ref_scope[i]
        assert all(pos[j] > pos[i] for j in scope)
        rec = plan["recipient"][i]
        if scope:
            assert rec in scope and pos[rec] == min(pos[j] for j in scope)
        else:
            assert rec == NO_AGENT
        assert set(bits(plan["senders"][i])) == {s for s in range(n) if plan["recipient"][s] == i}
        # the bucket an agent eliminates: its unary, its owned edges, its senders' messages
        union = set(bits(plan["owned"][i]))
        for s in bits(plan["senders"][i]):
            union |= set(bits(plan["scope"][s]))
        assert union - {i} == scope
    for i, j in edge_list(n, adj):
        owners = [a for a, b in ((i, j), (j, i)) if plan["owned"][a] >> b & 1]
        assert owners == [i if pos[i] < pos[j] else j]
    assert sum(len(bits(m)) for m in plan["owned"]) == len(edge_list(n, adj))
    comps = components(n, adj)
    roots = set(bits(plan["roots"]))
    assert roots == {i for i in range(n) if plan["recipient"][i] == NO_AGENT}
    assert len(roots) == len(comps)
    k = 0
    for comp in comps:  # contiguous in the order, last one is the root
        assert set(order[k:k + len(comp)]) == comp
        k += len(comp)
        root = order[k - 1]
        assert root in roots and all(plan["component"][v] == root for v in comp)
    width = max(len(bits(m)) for m in plan["scope"])
    assert plan["width"] == width and plan["max_table"] == 3 ** width
    assert plan["actions"] == 3


def test_plans_of_the_shapes(vec):
    names = sorted(SHAPES)
    text = "".join(graph_text(*SHAPES[s]) for s in names)
    plans = parse_plans(vec("plan", stdin=text).stdout)
    for name, plan in zip(names, plans):
        assert plan["rc"] == 0
        check_plan(*SHAPES[name], plan)
        assert plan["width"] == WIDTHS[name], name


def test_plans_of_random_graphs(vec):
    rnd = random.Random(11)
    graphs = []
    for _ in range(400):
        n = rnd.randint(1, 8)
        p = rnd.choice([0.15, 0.3, 0.5, 0.8])
        graphs.append(edges_graph(n, [e for e in itertools.combinations(range(n), 2)
                                      if rnd.random() < p]))
    plans = parse_plans(vec("plan", stdin="".join(graph_text(*g) for g in graphs)).stdout)
    assert len(plans) == len(graphs)
    for g, plan in zip(graphs, plans):
        check_plan(*g, plan)
    # random trees (forests) always have width <= 1
    for _ in range(50):
        n = rnd.randint(2, 8)
        tree = edges_graph(n, [(rnd.randrange(i), i) for i in range(1, n)])
        assert parse_plans(vec("plan", stdin=graph_text(*tree)).stdout)[0]["width"] == 1


def test_example_plans(vec):
    """The plans quoted in the hand-over: (a) edges 0-1, 0-2 with 3 and 4
    alone, (b) a path, (c) a star centred on 2."""
    a = edges_graph(5, [(0, 1), (0, 2)])
    plans = parse_plans(vec("plan", stdin="".join(
        graph_text(*g) for g in (a, SHAPES["path5"], SHAPES["star5"]))).stdout)
    pa, pb, pc = plans
    assert pa["order"] == [1, 0, 2, 3, 4] and pa["recipient"] == [2, 0, 255, 255, 255]
    assert pa["roots"] == 0b11100
    assert pb["order"] == [0, 1, 2, 3, 4] and pb["recipient"] == [1, 2, 3, 4, 255]
    assert pc["order"] == [0, 1, 3, 2, 4] and pc["recipient"] == [2, 2, 4, 2, 255]
    assert pc["senders"][2] == 0b1011


@pytest.mark.parametrize("graph", [
    (0, []),                         # no agents
    (9, [0] * 9),                    # too many
    (2, [0b10, 0b00]),               # asymmetric
    (3, [0b001, 0, 0]),              # self loop
    (3, [0b1000, 0, 0]),             # neighbour beyond n
    (8, [0b10, 0b1, 0, 0, 0, 0, 0, 0b10000000]),  # self loop on agent 7
])
def test_bad_adjacency_is_refused(vec, graph):
    n, adj = graph
    plans = parse_plans(vec("plan", stdin=graph_text(n, adj)).stdout)
    assert plans == [{"rc": -1}]


# ---- single elimination steps against the contract ----

def table_index(scope, joint):
    idx, mult = 0, 1
    for i in bits(scope):  # ascending id: lowest id least significant
        idx += joint[i] * mult
        mult *= 3
    return idx


def model_eliminate(self, scope, unary, pairs, msgs):
    out, br = [], []
    for x in range(3 ** len(bits(scope))):
        joint = dict(zip(bits(scope), decode(x, len(bits(scope)))))
        sums = []
        for a in range(3):
            joint[self] = a
            s = unary[a] if unary else 0
            s += sum(t[a][joint[o]] for o, t in pairs)
            s += sum(t[table_index(ms, joint)] for ms, t in msgs)
            sums.append(s)
        best = max(sums)
        out.append(max(-32767, min(32767, best)))
        br.append(sums.index(best))
    return out, br


def elim_text(self, scope, unary, pairs, msgs):
    words = [self, scope, 1 if unary else 0] + (unary or []) + [len(pairs)]
    for o, t in pairs:
        words += [o] + [v for row in t for v in row]
    words.append(len(msgs))
    for ms, t in msgs:
        words += [ms] + t
    return " ".join(map(str, words)) + "\n"


def parse_elim(text):
    lines = text.splitlines()
    return [(int(lines[k]), [int(v) for v in lines[k + 1].split()],
             [int(v) for v in lines[k + 2].split()]) for k in range(0, len(lines), 3)]


def test_eliminate_matches_its_contract_on_random_inputs(vec):
    rnd = random.Random(3)
    cases = []
    for _ in range(300):
        self = rnd.randrange(8)
        others = [i for i in range(8) if i != self]
        scope = sum(1 << i for i in rnd.sample(others, rnd.randint(0, 4)))
        allowed = bits(scope | 1 << self)
        big = rnd.random() < 0.3  # values that make sums and messages saturate
        lim = 32767 if big else 3000
        unary = [rnd.randint(-lim, lim) for _ in range(3)] if rnd.random() < 0.8 else None
        pairs = [(o, [[rnd.randint(-lim, lim) for _ in range(3)] for _ in range(3)])
                 for o in bits(scope) if rnd.random() < 0.5]
        msgs = []
        for _ in range(rnd.randint(0, 4)):
            ms = sum(1 << i for i in allowed if rnd.random() < 0.5)
            msgs.append((ms, [rnd.randint(-lim, lim) for _ in range(3 ** len(bits(ms)))]))
        cases.append((self, scope, unary, pairs, msgs))
    got = parse_elim(vec("elim", stdin="".join(elim_text(*c) for c in cases)).stdout)
    assert len(got) == len(cases)
    for c, (scope, out, br) in zip(cases, got):
        assert scope == c[1]
        assert (out, br) == model_eliminate(*c), c


def test_eliminate_saturates_the_message_but_chooses_on_exact_sums(vec):
    # a_self = 0: 32000 + 8000 = 40000; a_self = 1: 32767 + 7000 = 39767;
    # both saturate to 32767 but 0 is the better one. Negative side likewise.
    pos = (0, 0b10, [32000, 32767, 0], [(1, [[8000] * 3, [7000] * 3, [0] * 3])], [])
    neg = (0, 0, [-32767, -32767, -32768], [], [(0b1, [-30000, -20000, -32767])])
    (s1, out1, br1), (s2, out2, br2) = parse_elim(vec("elim", stdin=elim_text(*pos) +
                                                      elim_text(*neg)).stdout)
    assert out1 == [32767] * 3 and br1 == [0] * 3
    assert out2 == [-32767] and br2 == [1]   # -52767 clamps to -32767, never -32768


def test_eliminate_breaks_ties_to_the_lowest_action(vec):
    # sums over a_0 = 0, 1, 2:  a_self 0: 7 14 5;  1: 7 7 7;  2: 7 9 7
    # a_0 = 0: three-way tie -> 0; a_0 = 2: tie of 1 and 2 -> 1
    case = (4, 0b1, [5, 7, 7], [(0, [[2, 9, 0], [0, 0, 0], [0, 2, 0]])], [])
    (_, out, br), = parse_elim(vec("elim", stdin=elim_text(*case)).stdout)
    assert out == [7, 14, 7] and br == [0, 0, 1]


def test_eliminate_refuses_inputs_outside_its_scope(vec):
    bad = [
        (1, 0b100, None, [(3, [[0] * 3] * 3)], []),            # owned edge not in scope
        (1, 0b1100, None, [(3, [[0] * 3] * 3), (2, [[0] * 3] * 3)], []),  # not ascending
        (1, 0b100, None, [], [(0b1, [0, 0, 0])]),               # message over agent 0
        (1, 0b110, None, [], []),                               # self in scope
    ]
    res = vec("elim", stdin="".join(elim_text(*c) for c in bad)).stdout.split()
    assert res == ["bad"] * len(bad)


# ---- generated header ----

def header_defs(text):
    defs = {}
    for m in re.finditer(r"^#define (\w+) (.*)$", text, re.M):
        val = m.group(2).strip()
        if val.startswith("{"):
            defs[m.group(1)] = [int(v, 0) for v in val.strip("{} ").split(",")]
        elif re.fullmatch(r"0x[0-9A-F]+|\d+", val):
            defs[m.group(1)] = int(val, 0)
    return defs


def test_header_matches_the_plan_and_is_deterministic(vec):
    for name in ("disconnected", "K5", "grid2x3", "n1"):
        n, adj = SHAPES[name]
        first = vec("header", "LG", stdin=graph_text(n, adj)).stdout
        assert first == vec("header", "LG", stdin=graph_text(n, adj)).stdout
        plan = parse_plans(vec("plan", stdin=graph_text(n, adj)).stdout)[0]
        d = header_defs(first)
        assert d["LG_N"] == n and d["LG_ACTIONS"] == 3 and d["LG_ADJ"] == adj
        for key, field in (("ORDER", "order"), ("POSITION", "position"), ("SCOPE", "scope"),
                           ("RECIPIENT", "recipient"), ("SENDERS", "senders"),
                           ("OWNED_EDGES", "owned"), ("COMPONENT", "component")):
            assert d["LG_" + key] == plan[field], key
        assert d["LG_ROOTS"] == plan["roots"] and d["LG_WIDTH"] == plan["width"]
        assert d["LG_MAX_TABLE"] == plan["max_table"]
        assert not re.search(r"\d\d:\d\d|20\d\d", first)  # no time stamps
    for prefix in ("9LG", "L-G", ""):
        assert vec("header", prefix, stdin="2 2 1\n", ok=False).returncode == 1


HEADER_PROBE = r"""
#include "plan.h"
#define VE_MAX_TABLE LG_MAX_TABLE
#include "VariableElimination.h"

/* What firmware does with the plan: size tables, index arrays by agent. */
static const uint8_t order[LG_N] = LG_ORDER;
static const uint8_t scope[LG_N] = LG_SCOPE;
static const uint8_t recipient[LG_N] = LG_RECIPIENT;
static const uint8_t senders[LG_N] = LG_SENDERS;
static const uint8_t owned[LG_N] = LG_OWNED_EDGES;
typedef char width_is_2[(LG_WIDTH == 2 && LG_MAX_TABLE == 9 && LG_ACTIONS == VE_ACTIONS) ? 1 : -1];

ve_msg_t msg;
uint8_t br[LG_MAX_TABLE];
uint8_t sink;

void probe(uint8_t self)
{
  ve_eliminate(self, scope[self], 0, 0, 0, 0, 0, 0, &msg, br);
  sink = (uint8_t)(order[0] + recipient[self] + senders[self] + owned[self]);
}
"""


def test_generated_header_compiles_into_firmware_style_code(vec, tmp_path):
    n, adj = SHAPES["grid2x3"]
    (tmp_path / "plan.h").write_text(vec("header", "LG", stdin=graph_text(n, adj)).stdout)
    src = tmp_path / "probe.c"
    src.write_text(HEADER_PROBE)
    avr_gcc = shutil.which("avr-gcc")
    assert avr_gcc, "avr-gcc is required"
    for cc in ("gcc", avr_gcc):
        cmd = [cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-I", str(tmp_path), "-I", VE,
               "-c", str(src), "-o", str(tmp_path / "probe.o")]
        if cc == avr_gcc:
            cmd[1:1] = ["-mmcu=atmega128", "-Os"]
        res = subprocess.run(cmd, capture_output=True, text=True)
        assert res.returncode == 0, (cc, res.stderr)


# ---- the runtime on the mote ----

AVR_PROBE = r"""
#include "VariableElimination.h"

ve_msg_t in[3], out;
int16_t unary[VE_ACTIONS];
int16_t pair[2][VE_ACTIONS][VE_ACTIONS];
uint8_t other[2], br[VE_MAX_TABLE], joint[VE_MAX_AGENTS];
uint16_t sink16;
uint8_t sink8;

/* Not inlined, so its size is the size of one ve_eliminate. */
__attribute__((noinline)) void probe_eliminate(uint8_t self, uint8_t scope, uint8_t np, uint8_t ni)
{
  ve_eliminate(self, scope, unary, (const int16_t (*)[VE_ACTIONS][VE_ACTIONS])pair, other, np,
               in, ni, &out, br);
}

#ifndef ELIM_ONLY
__attribute__((noinline)) void probe_rest(uint8_t self, uint8_t scope)
{
  sink8 = ve_best_response(scope, br, joint);
  sink16 = (uint16_t)(ve_index(scope, joint) + ve_table_size(scope) + ve_stride(scope, self) +
                      ve_popcount(scope));
  ve_unindex(scope, sink16, joint);
  sink8 = (uint8_t)(sink8 + ve_inputs_ok(self, scope, other, 2, in, 3));
}
#endif
"""


def avr_text_size(obj):
    size = shutil.which("avr-size") or "avr-size"
    out = subprocess.run([size, str(obj)], capture_output=True, text=True, check=True).stdout
    return int(out.splitlines()[1].split()[0])


@pytest.mark.parametrize("actions", [3, 2])
def test_runtime_compiles_for_the_mote(tmp_path, actions):
    avr_gcc = shutil.which("avr-gcc")
    assert avr_gcc, "avr-gcc is required (make deps installs gcc-avr)"
    src = tmp_path / "probe.c"
    src.write_text(AVR_PROBE)
    sizes = {}
    for name, extra in (("all", []), ("eliminate", ["-DELIM_ONLY"])):
        obj = tmp_path / (name + ".o")
        res = subprocess.run([avr_gcc, "-mmcu=atmega128", "-Os", "-std=c99", "-Wall", "-Wextra",
                              "-Wconversion", "-Werror", "-DVE_ACTIONS=%d" % actions] + extra +
                             ["-I", VE, "-c", str(src), "-o", str(obj)],
                             capture_output=True, text=True)
        assert res.returncode == 0, res.stderr
        nm = shutil.which("avr-nm") or "avr-nm"
        undefined = subprocess.run([nm, "-u", str(obj)], capture_output=True, text=True,
                                   check=True).stdout.split()
        helpers = [u for u in undefined if u.startswith("__") and u != "U"]
        # no float (..sf../..df..) and no 64-bit (..di..) helpers on the mote
        assert not [h for h in helpers if "sf" in h or "df" in h or re.search(r"di\d$", h)], \
            helpers
        sizes[name] = avr_text_size(obj)
    # "eliminate" is ve_eliminate alone, with the helpers gcc kept out of line
    print("avr .text (VE_ACTIONS=%d, VE_MAX_TABLE=27): ve_eliminate %d B, every function %d B"
          % (actions, sizes["eliminate"], sizes["all"]))
    assert sizes["eliminate"] < 1024  # flash is 128 KB, but keep it small


def test_runtime_compiles_as_plain_c99_on_the_host(tmp_path):
    from conftest import compile_host_c99
    res = compile_host_c99(tmp_path, AVR_PROBE, VE)
    assert res.returncode == 0, res.stderr


NESC_CONFIG = """
configuration VeProbeAppC { }
implementation {
  components MainC, VeProbeC, LedsC;
  VeProbeC.Boot -> MainC;
  VeProbeC.Leds -> LedsC;
}
"""

NESC_MODULE = """
#include "VariableElimination.h"

module VeProbeC {
  uses interface Boot;
  uses interface Leds;
}
implementation {
  ve_msg_t inbox[1], msg;
  int16_t unary[VE_ACTIONS] = {1, 5, 2};
  int16_t pair[1][VE_ACTIONS][VE_ACTIONS] = {{{0, 1, 2}, {3, 4, 5}, {6, 7, 8}}};
  uint8_t other[1] = {1};
  uint8_t br[VE_MAX_TABLE], joint[VE_MAX_AGENTS];

  event void Boot.booted() {
    inbox[0].scope = 0x01;
    ve_eliminate(0, 0x02, unary, (const int16_t (*)[VE_ACTIONS][VE_ACTIONS])pair, other, 1,
                 inbox, 1, &msg, br);
    joint[1] = 2;
    if (ve_best_response(0x02, br, joint) == 1) /* a_1 = 2: 1 and 2 tie at 10 */
      call Leds.led0On();
  }
}
"""


def test_runtime_builds_in_a_nesc_module_for_the_mica2(tmp_path):
    """The real consumer is nesC: its parser and -Wnesc-all see the header too."""
    (tmp_path / "VeProbeAppC.nc").write_text(NESC_CONFIG)
    (tmp_path / "VeProbeC.nc").write_text(NESC_MODULE)
    (tmp_path / "Makefile").write_text(
        "COMPONENT=VeProbeAppC\nCFLAGS += -I%s\ninclude %s\n"
        % (VE, os.path.join(ROOT, "support", "make", "Makerules")))
    res = run_make(["mica2"], cwd=str(tmp_path))
    assert res.returncode == 0, res.stdout + res.stderr
    assert "warning" not in (res.stdout + res.stderr).lower(), res.stdout + res.stderr
    assert (tmp_path / "build" / "mica2" / "main.exe").exists()
