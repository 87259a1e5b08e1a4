"""Hostile input never crashes a node or changes its state: fuzzed team messages, plans."""
import string

from hypothesis import given, strategies as st

from bite.engine import Engine
from bite.knowledge.base import KnowledgeBase
from bite.knowledge.facts import Fact
from bite.team.messages import ALL_KINDS, TeamMsg
from bite.plan.model import check_plan
from bite.team.validate import refusal
from helpers import sample_plan

PLAN = sample_plan()
TEAM = ("r1", "r2", "r3")
text = st.text(string.printable, max_size=40)
facts = st.builds(Fact, st.integers(-5, 10**6), st.sampled_from(list(TEAM) + ["", "x"]),
                  st.sampled_from(sorted(PLAN.condition_keys()) + ["", "k"]), text)
messages = st.builds(
    TeamMsg, sender=st.sampled_from(list(TEAM) + ["mallory", ""]),
    kind=st.sampled_from(sorted(ALL_KINDS) + ["JUNK", ""]),
    counter=st.integers(0, 2**40), barrier=st.one_of(text, st.just("expand:x")),
    team=st.lists(st.sampled_from(list(TEAM) + ["z"]), max_size=5).map(tuple),
    nodes=st.lists(st.one_of(text, st.sampled_from(list(PLAN.nodes))), max_size=5).map(tuple),
    phase=st.one_of(text, st.sampled_from(["HALTED", "MONITORING", "VOTING"])),
    catchup=st.booleans(),
    facts=st.lists(facts, max_size=4).map(tuple),
    recipients=st.lists(st.sampled_from(list(TEAM) + ["q"]), max_size=4).map(tuple),
    seqs=st.lists(st.integers(0, 2**20), max_size=4).map(tuple),
    stack=st.lists(text, max_size=3).map(tuple))


def snapshot(engine):
    return ([e.ident for e in engine.stack], sorted(engine.running), engine.phase)


@given(st.lists(messages, min_size=1, max_size=30))
def test_engine_and_kb_survive_anything_that_passes_the_filter(batch):
    engine = Engine("r1", PLAN, TEAM)
    kb = KnowledgeBase("r1", PLAN, TEAM)
    engine.start(0.0)
    for i, msg in enumerate(batch):
        if refusal(msg, TEAM) is None:
            engine.on_message(msg, 0.1 + i * 0.01)
            kb.on_message(msg, 0.1 + i * 0.01)
        engine.on_tick(0.1 + i * 0.01)
        kb.on_tick(0.1 + i * 0.01)
    # (a fresh engine waits at the root whatever arrives: test_fuzz_phases.py starts
    # from every phase of a real run)
    assert set(engine.running) <= {e.ident for e in engine.stack}


@given(st.lists(messages, min_size=1, max_size=30))
def test_outsiders_change_nothing(batch):
    engine = Engine("r1", PLAN, TEAM)
    kb = KnowledgeBase("r1", PLAN, TEAM)
    engine.start(0.0)
    before, values = snapshot(engine), kb.store.snapshot()
    for msg in batch:
        forged = TeamMsg(**{**msg.__dict__, "sender": "mallory"})
        assert refusal(forged, TEAM) == "foreign_sender" or forged.kind not in ALL_KINDS
        engine.on_message(forged, 0.1)
        kb.on_message(forged, 0.1)
    assert snapshot(engine) == before and kb.store.snapshot() == values


@given(st.text(max_size=400))
def test_the_plan_parser_never_raises(tmp_path_factory, body):
    path = tmp_path_factory.mktemp("fuzz") / "plan.xml"
    path.write_text(body)
    plan, problems = check_plan(str(path))
    assert plan is not None or problems


@given(st.recursive(st.sampled_from(["<node/>", '<node nodeName="a"/>', "<preCond/>",
                                     "<behaviorName>B</behaviorName>",
                                     '<heirarchicalEdge from="a" to="a"/>', "text"]),
                    lambda inner: st.lists(inner, max_size=4).map(
                        lambda parts: "<nodes>" + "".join(parts) + "</nodes>"),
                    max_leaves=12))
def test_structured_plan_fuzz_reports_instead_of_raising(tmp_path_factory, body):
    path = tmp_path_factory.mktemp("fuzz") / "plan.xml"
    path.write_text(f"<data>{body}</data>")
    plan, problems = check_plan(str(path))
    assert plan is not None or any(p.severity == "error" for p in problems)
