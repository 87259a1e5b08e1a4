"""Per-robot params, checked answers and named disagreements, engine by engine and in
the simulation (the mission the issue found broken: each picker its own zone)."""
from bite.team import causes
from bite.engine import Engine
from bite.team.messages import (HEARTBEAT, READY, CallAllocate, EngineEvent, Halt, Send,
                           StartEntry, TeamMsg)
from bite.missions.generate import Mission, NodeSpec
from bite.missions.simulate import NETWORKS, differences, simulate
from bite.missions.reference import run_reference
from bite.missions.strategies import Allocation, Traitor

ROBOTS = ("w1", "w2", "w3", "w4", "w5")
# The mission: at the root the last robot guards alone and the other four pick
# together, each picker with its own zone; `pick` expands with allocate-all into a leaf.
ZONES = Mission(
    seed=0, robots=ROBOTS,
    nodes=(NodeSpec("root", children=("pick", "guard"), termconds=("done_root",),
                    delay=12.0, allocate="split_zones"),
           NodeSpec("pick", children=("search",), termconds=("done_pick",), delay=6.0,
                    allocate="all_together"),
           NodeSpec("guard", termconds=("done_guard",), delay=4.0),
           NodeSpec("search")),
    initial=(),
    methods=(("split_zones", Allocation("last_alone", params="per_robot")),
             ("all_together", Allocation("together"))))


def of(actions, kind):
    return [a for a in actions if isinstance(a, kind)]


def ready(sender, barrier, team):
    return TeamMsg(sender=sender, kind=READY, barrier=barrier, team=team)


def at_root_decision(robot):
    """`robot`'s engine of the zone mission once the whole team met at the root."""
    engine = Engine(robot, ZONES.plan(), ROBOTS)
    barrier = [a.msg for a in of(engine.start(0.0), Send) if a.msg.kind == READY][0]
    out = []
    for other in ROBOTS:
        if other != robot:
            out += engine.on_message(ready(other, barrier.barrier, ROBOTS), 0.01)
    return engine, of(out, CallAllocate)[0]


def test_members_given_their_own_params_compute_one_identity_and_meet():
    barriers = set()
    for index, robot in enumerate(ROBOTS[:4]):
        engine, call = at_root_decision(robot)
        out = engine.on_allocate_answer(call.request, "pick", ROBOTS[:4], f"zone-{index}",
                                        0.02)
        assert engine.stack[-1].params == f"zone-{index}"
        barriers |= {a.msg.barrier for a in of(out, Send) if a.msg.kind == READY}
    assert len(barriers) == 1, "one barrier under pick, whatever each picker's zone"


def test_the_zone_mission_runs_as_the_reference_says_with_each_zone_as_given():
    reference = run_reference(ZONES)
    for robot, zone in zip(ROBOTS[:4], range(4)):
        assert reference.runs[robot] == [("root", ROBOTS, ""),
                                         ("pick", ROBOTS[:4], f"zone-{zone}"),
                                         ("search", ROBOTS[:4], "")]
    assert reference.runs["w5"] == [("root", ROBOTS, ""), ("guard", ("w5",), "zone-4")]
    for net in range(len(NETWORKS)):
        assert differences(ZONES, net, NETWORKS[net]) == []


def test_answers_that_break_the_rules_halt_with_the_service_request_and_answer():
    cases = [("", ROBOTS[:4], "the node is empty"),
             ("patrol", ROBOTS[:4], "'patrol' is not one of the candidate nodes"),
             ("pick", ("w2", "w3"), "newTeam leaves out 'w1'"),
             ("pick", ("w1", "w9"), "newTeam names ['w9'], who are not in currentTeam")]
    for node, team, problem in cases:
        engine, call = at_root_decision("w1")
        out = engine.on_allocate_answer(call.request, node, team, "p", 0.02)
        [halt] = of(out, Halt)
        assert not halt.ok and problem in halt.reason
        assert "allocation service 'split_zones' of robot 'w1'" in halt.reason
        assert "asked nodes ['pick', 'guard'] currentTeam ['w1', 'w2', 'w3', 'w4', 'w5']" \
            in halt.reason
        assert f"answered node '{node}' newTeam {sorted(set(team))} params 'p'" in halt.reason


def heartbeat_of(engine, now):
    return [a.msg for a in of(engine.on_tick(now), Send) if a.msg.kind == HEARTBEAT][-1]


def test_a_disagreement_is_named_once_and_the_sub_team_goes_on_without_the_other():
    """w1 takes w4 along to pick; w4's own answer sends it to guard alone."""
    w1, call = at_root_decision("w1")
    w1.on_allocate_answer(call.request, "pick", ROBOTS[:4], "zone-0", 0.02)
    w4, call4 = at_root_decision("w4")
    w4.on_allocate_answer(call4.request, "guard", ("w4",), "", 0.02)
    events = []
    now = 0.02
    while now < 12.0:           # 12 s: six failure timeouts of w4 elsewhere
        now += 0.2
        beat = heartbeat_of(w4, now)
        events += of(w1.on_message(beat, now), EngineEvent)
        events += of(w1.on_tick(now), EngineEvent)
    [named] = [e for e in events if e.kind == "DISAGREEMENT"]
    # its own answer, and the teammate whose answer contradicts it
    assert (named.node, named.team, named.peer) == ("pick", ROBOTS[:4], "w4")
    assert named.cause == causes.ALLOCATION and named.barrier.startswith("expand:")
    # (w2, w3 and w5 say nothing here: after the startup grace they are declared failed)
    assert [e for e in events if e.kind == "FAILURE" and "w4" in e.team] == []
    assert w1.stack[1].team == ("w1", "w2", "w3") and "w4" not in w1.barrier.members
    assert "w4" not in w1.failed and w1.phase != "HALTED"


def test_the_robot_left_out_names_the_disagreement_too_and_fails_nobody():
    w1, call = at_root_decision("w1")
    w1.on_allocate_answer(call.request, "pick", ROBOTS[:4], "zone-0", 0.02)
    w4, call4 = at_root_decision("w4")
    w4.on_allocate_answer(call4.request, "guard", ("w4",), "", 0.02)
    beat = heartbeat_of(w1, 0.3)
    named = [e for e in of(w4.on_message(beat, 0.3), EngineEvent)
             if e.kind == "DISAGREEMENT"]
    assert len(named) == 1
    assert (named[0].node, named[0].team, named[0].peer) == ("guard", ("w4",), "w1")
    assert w4.stack[-1].team == ("w4",)


def test_decisions_taken_with_different_members_are_not_a_disagreement():
    """A robot that decided without a teammate it declared failed answered another
    question: that is for the failure detector, not a disagreement of the methods."""
    w1, call = at_root_decision("w1")
    w1.on_allocate_answer(call.request, "pick", ROBOTS[:4], "zone-0", 0.02)
    w2, call2 = at_root_decision("w2")
    w2.on_allocate_answer(call2.request, "pick", ROBOTS[:4], "zone-1", 0.02)
    beat = heartbeat_of(w2, 0.3)
    altered = TeamMsg(sender="w2", kind=HEARTBEAT, nodes=beat.nodes, barrier=beat.barrier,
                      answers=tuple(a.replace("w1+w2+w3+w4+w5", "w2+w3+w4+w5")
                                    .replace("@w1+w2+w3+w4@", "@w2+w3+w4@")
                                    for a in beat.answers))
    out = w1.on_message(altered, 0.3)
    assert not [e for e in of(out, EngineEvent) if e.kind == "DISAGREEMENT"]


def test_an_inconsistent_zone_allocation_in_the_simulation():
    mission = ZONES.with_method("split_zones", Traitor(Allocation(
        "last_alone", params="per_robot"), "w2"))
    got = simulate(mission, 1, NETWORKS[1], run_reference(ZONES))
    reports = got.events("DISAGREEMENT")
    assert {line.robot for line in reports} == {"w1", "w2", "w3", "w4"}
    assert got.events("FAILURE") == [] and all(got.halted.values())
    starts = [(t.node, t.team) for t in got.sim.lines("w2", "START")]
    assert ("pick", ("w2",)) in starts and ("search", ("w2",)) in starts
    assert ("pick", ("w1", "w3", "w4")) in [(t.node, t.team)
                                           for t in got.sim.lines("w1", "STOP")]


def test_a_heartbeat_carries_the_answers_behind_its_stack():
    w1, call = at_root_decision("w1")
    w1.on_allocate_answer(call.request, "pick", ROBOTS[:4], "zone-0", 0.02)
    beat = heartbeat_of(w1, 0.3)
    [answer] = beat.answers
    assert answer.split("@")[2:] == ["pick", "w1+w2+w3+w4", "w1+w2+w3+w4+w5"]
    assert "zone" not in answer, "params are each robot's own: never in an identity"
    assert of(w1.on_tick(0.3), StartEntry) == []


def test_malformed_answers_are_refused_by_the_channel_and_ignored_by_the_engine():
    from bite.team.validate import refusal
    w2, call = at_root_decision("w2")
    w2.on_allocate_answer(call.request, "pick", ROBOTS[:4], "zone-1", 0.02)
    good = heartbeat_of(w2, 0.3)
    assert good.answers and refusal(good, ROBOTS) is None
    for answers in [("no-separators",), ("expand:x@id@node@@w1",), ("@@@@",),
                    ("expand:x@id@@w1@w1",)]:
        bad = TeamMsg(sender="w2", kind=HEARTBEAT, nodes=good.nodes, answers=answers)
        assert refusal(bad, ROBOTS) == "bad_fields"
        engine, _call = at_root_decision("w1")
        assert not [e for e in of(engine.on_message(bad, 0.3), EngineEvent)
                    if e.kind == "DISAGREEMENT"]
    ready_with_answers = TeamMsg(sender="w2", kind=READY, barrier="expand:abc",
                                 team=ROBOTS, answers=good.answers)
    assert refusal(ready_with_answers, ROBOTS) == "bad_fields"


def test_the_reference_interpreter_is_written_apart_from_the_engine():
    import ast
    import bite.missions.reference
    tree = ast.parse(open(bite.missions.reference.__file__, encoding="utf-8").read())
    imported = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    imported |= {alias.name for node in ast.walk(tree) if isinstance(node, ast.Import)
                 for alias in node.names}
    assert not {m for m in imported if m and m.startswith("bite.")} - {"bite.missions.generate"}
