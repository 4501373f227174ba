"""The learners are what lib/drl's directories declare (tools/drl/learners.py):
a new directory is a learner everywhere, and a declaration left out or wrong
is an error that names it, never a silent 0."""

import os
import shutil

import pytest

from conftest import ROOT
from drl import experiment, learners, memory, report

LIB = os.path.join(ROOT, "lib", "drl")


@pytest.fixture
def lib_copy(tmp_path, monkeypatch):
    """A copy of lib/drl's learner declarations (and the headers beside
    them that declarations include) that a test may edit."""
    for name in os.listdir(LIB):
        if name.endswith(".h"):
            shutil.copy(os.path.join(LIB, name), tmp_path / name)
        if os.path.isfile(os.path.join(LIB, name, "LearnerC.nc")):
            os.makedirs(tmp_path / name)
            for f in ("LearnerC.nc", "LearnerConfig.h"):
                shutil.copy(os.path.join(LIB, name, f), tmp_path / name / f)
    monkeypatch.setattr(learners, "LIB", str(tmp_path))
    learners.all_learners.cache_clear()
    yield tmp_path
    learners.all_learners.cache_clear()


def edit(path, old, new):
    text = open(path).read()
    assert old in text
    open(path, "w").write(text.replace(old, new))


def test_message_kinds_are_numbered_from_the_declarations_and_their_headers():
    assert learners.get("dvf").kinds == {0: "value"}
    assert learners.get("cql").kinds == {0: "ve_up", 1: "ve_down", 2: "delta"}
    assert learners.get("fmq").kinds == {0: "reward"}         # from FMQConfig.h and the RewardChoice.h it includes
    for l in learners.all_learners():
        assert set(l.messages) <= set(l.kinds.values()), l.name


def test_every_directory_with_a_learner_is_listed_in_its_declared_order():
    dirs = sorted(d for d in os.listdir(LIB) if os.path.isfile(os.path.join(LIB, d, "LearnerC.nc")))
    assert sorted(learners.names()) == dirs
    orders = [learners.get(n).order for n in learners.names()]
    assert orders == sorted(orders)
    assert experiment.algorithms() == learners.names()
    # The centralized learner's joint table does not fit: its build refuses
    # (test_learners) and the tools leave it out of everything on the chip.
    assert "central" not in learners.on_mica2()
    assert set(learners.names()) - set(learners.on_mica2()) == {"central"}


def test_a_new_directory_is_a_new_learner_in_lists_and_report_order(lib_copy):
    shutil.copytree(lib_copy / "il", lib_copy / "il2")
    edit(lib_copy / "il2" / "LearnerConfig.h", '#define DRL_NAME "il"', '#define DRL_NAME "il2"')
    edit(lib_copy / "il2" / "LearnerConfig.h", "#define DRL_ORDER 1\n", "#define DRL_ORDER 11\n")
    assert learners.names()[-1] == "il2" and "il2" in learners.on_mica2()
    summaries = [{"algorithm": a, "environment": "deterministic", "setting": "1"} for a in ("il2", "central", "il")]
    assert [s["algorithm"] for s in sorted(summaries, key=report._key)] == ["il", "central", "il2"]


@pytest.mark.parametrize("old,new,words", [
    ('#define DRL_TITLE "DVF"\n', "", ["lib/drl/dvf/LearnerConfig.h", "does not define DRL_TITLE"]),
    ('#define DRL_NAME "dvf"', '#define DRL_NAME "dfv"', ['DRL_NAME is "dfv"', '"dvf"']),
    ('#define DRL_VALUE_TABLES "QTableC.q"', '#define DRL_VALUE_TABLES ""', ["DRL_VALUE_TABLES names no table"]),
    ('#define DRL_VALUE_TABLES "QTableC.q"', '#define DRL_VALUE_TABLES "QTableC_q"', ["'QTableC_q'",
                                                                                     "Component.variable"]),
    ('#define DRL_MESSAGES "value:linked"', '#define DRL_MESSAGES "value:neighbours"', ["'value:neighbours'"]),
    ("#define DRL_ORDER 4\n", "#define DRL_ORDER 1\n", ["dvf", "il", "share a DRL_ORDER"]),
    ("#define DRL_KIND_VALUE 0\n", "", ["lib/drl/dvf/LearnerConfig.h", "kind value has no DRL_KIND_VALUE"]),
    ("#define DRL_KIND_VALUE 0\n", "#define DRL_KIND_VALUE 0\n#define DRL_GAMMA16 58982U\n",
     ["lib/drl/dvf/LearnerConfig.h", "DRL_GAMMA16", "without an #ifndef guard"]),
])
def test_a_bad_declaration_is_an_error_that_names_it(lib_copy, old, new, words):
    edit(lib_copy / "dvf" / "LearnerConfig.h", old, new)
    with pytest.raises(learners.LearnerError) as e:
        learners.names()
    for w in words:
        assert w in str(e.value).replace(str(lib_copy), "lib/drl")


@pytest.mark.parametrize("learner", learners.names())
def test_a_studied_default_is_the_one_the_build_reads(learner):
    from drl import sweep
    read = sweep.parameters(learner)                 # from the files the build of Setting 2 read
    l = learners.get(learner)
    assert {s: report.define_value(read[n]) for s, n in l.studies.items()} == l.defaults


def test_a_studied_parameter_has_its_declared_default(lib_copy):
    # What a sensitivity study reuses as its default point (drl.results).
    assert learners.get("il").defaults == {"gamma": 32768, "alpha": 3, "epsilon": 655}
    assert learners.get("cql").defaults == {"gamma": 32768, "alpha": 5, "epsilon": 655}    # its own constant alpha
    assert "alpha" not in learners.get("optdrl").defaults
    edit(lib_copy / "cql" / "LearnerConfig.h", "#define DRL_CQL_ALPHA_SHIFT 5\n", "#define DRL_CQL_ALPHA_SHIFT 4\n")
    learners.all_learners.cache_clear()
    assert learners.get("cql").defaults["alpha"] == 4
    edit(lib_copy / "cql" / "LearnerConfig.h", "#ifndef DRL_CQL_ALPHA_SHIFT\n#define DRL_CQL_ALPHA_SHIFT 4\n#endif\n", "")
    learners.all_learners.cache_clear()
    with pytest.raises(learners.LearnerError, match="DRL_CQL_ALPHA_SHIFT, but neither it nor lib/drl/Drl.h"):
        learners.names()


@pytest.mark.parametrize("learner", learners.names())
def test_every_declared_table_is_in_the_build_and_counted(learner):
    sim_dir = experiment.build(learner, "2")
    ram = memory.learner_ram(sim_dir)
    assert memory.build_learner(sim_dir) == learner
    assert 0 < ram["tables"] < ram["total"]
    assert memory.value_table_symbols(sim_dir)


def test_a_table_the_build_does_not_hold_is_an_error_not_zero_bytes(lib_copy):
    sim_dir = experiment.build("il", "2")
    edit(lib_copy / "il" / "LearnerConfig.h", '"QLearnerP.visits"', '"QLearnerP.visits QLearnerP.seen"')
    learners.all_learners.cache_clear()
    with pytest.raises(learners.LearnerError, match="declares the table QLearnerP.seen, which .* does not hold"):
        memory.learner_ram(sim_dir)


EXPLORATION_PRIMITIVES = ("drl_epsilon(", "drl_epsilon_greedy(", "drl_boltzmann_pick(", "drl_uniform_index")
POLICIES = ("EpsilonGreedyP.nc", "BoltzmannP.nc")


def test_every_learner_explores_through_one_action_selection_component():
    """Exploration is ExplorationC's alone: no learner draws its own
    exploratory actions or keeps its own epsilon schedule."""
    inline = []
    for top, _, files in os.walk(LIB):
        for f in files:
            if f.endswith(".nc") and f not in POLICIES:
                text = open(os.path.join(top, f)).read()
                inline += [f"{f}: {p}" for p in EXPLORATION_PRIMITIVES if p in text]
    assert inline == []
    for name in learners.names():
        wiring = "".join(open(os.path.join(LIB, name, f)).read()
                         for f in os.listdir(os.path.join(LIB, name)) if f.endswith(".nc"))
        assert "ExplorationC(" in wiring or "QLearnerC(" in wiring or "FMQC" in wiring, name
