"""Hostile and replayed input in every phase of a robot's engine, not only the first.

A fuzzer that starts from a fresh engine only ever sees it waiting at the root: random
barrier ids match nothing and a few ticks never pass the startup grace. Here the engine is
taken from the 3-robot sample in the simulation at moments it was joining, expanding,
monitoring, voting and halted (a copy at the first few times each phase began), then fed
messages the team really sent (replayed, duplicated, out of order, with a field changed
at random), method answers for real and made-up requests, behaviour exits and ticks. After
each step the stack must still be a stack of this robot: running entries on it, each
entry's team holding the robot and within the team above it, no identity twice.
"""
import copy
from typing import Dict, List, Tuple

from hypothesis import given, strategies as st

from bite.engine import EXPANDING, HALTED, JOINING, MONITORING, VOTING, Engine
from bite.team.messages import ALL_KINDS, TeamMsg
from bite.sim.simulation import Simulation
from helpers import sample_plan

PLAN = sample_plan()
TEAM = ("robot1", "robot2", "robot3")
ME = "robot1"
PHASES = (JOINING, EXPANDING, MONITORING, VOTING, HALTED)
COPIES = 3            # of each phase, at the first times it began


def _record() -> Tuple[Dict[str, List[Tuple[float, Engine]]], List[TeamMsg]]:
    """Copies of robot1's engine when each phase began (with the time), and every team
    message of two runs: a plain one, and one where robot1 starts again mid-mission (so
    it joins)."""
    copies: Dict[str, List[Tuple[float, Engine]]] = {phase: [] for phase in PHASES}
    sent: List[TeamMsg] = []
    for seed, restart in ((0, False), (1, True)):
        sim = Simulation(PLAN, list(TEAM), seed=seed)
        if restart:
            sim.restart(ME, 30.0, 31.0)
        apply, broadcast = sim._apply, sim._broadcast
        last = {"phase": None}

        def watched_apply(robot, actions, apply=apply, sim=sim, last=last):
            apply(robot, actions)
            engine = sim.robots[ME].engine
            if engine.phase != last["phase"]:
                last["phase"] = engine.phase
                if len(copies.get(engine.phase, [None] * COPIES)) < COPIES:
                    copies[engine.phase].append((sim.now, copy.deepcopy(engine)))

        def recorded_broadcast(sender, msg, broadcast=broadcast):
            sent.append(msg)
            broadcast(sender, msg)
        sim._apply, sim._broadcast = watched_apply, recorded_broadcast
        assert sim.run(until=3000) and sim.halted_ok()
    return copies, sent


COPIES_BY_PHASE, SENT = _record()
TO_ME = [m for m in SENT if m.sender != ME]
STARTS = [(phase, i) for phase in PHASES for i in range(len(COPIES_BY_PHASE[phase]))]


def test_the_runs_reach_every_phase():
    assert {p for p, _ in STARTS} == set(PHASES), \
        {p: len(c) for p, c in COPIES_BY_PHASE.items()}


def stack_problems(engine: Engine) -> List[str]:
    """What would make the engine's stack not a stack of this robot."""
    idents = [e.ident for e in engine.stack]
    problems = []
    if engine.phase not in PHASES:
        problems.append(f"phase {engine.phase}")
    if len(idents) != len(set(idents)):
        problems.append(f"an identity twice: {idents}")
    if not set(engine.running) <= set(idents):
        problems.append(f"running off the stack: {sorted(engine.running)} vs {idents}")
    for above, entry in zip([None] + engine.stack[:-1], engine.stack):
        if entry.node not in PLAN.nodes:
            problems.append(f"{entry.node} is not in the plan")
        if ME not in entry.team:
            problems.append(f"{entry.node} without this robot: {entry.team}")
        if above is not None and not set(entry.team) <= set(above.team):
            problems.append(f"{entry.node}'s team {entry.team} beyond {above.team}")
    return problems


names = st.sampled_from(list(TEAM) + ["robot9"])
changes = st.one_of(
    st.builds(lambda v: {"barrier": v}, st.sampled_from(sorted({m.barrier for m in SENT}))
              | st.text(max_size=12)),
    st.builds(lambda v: {"team": tuple(v)}, st.lists(names, max_size=4)),
    st.builds(lambda v: {"nodes": tuple(v)},
              st.lists(st.sampled_from(sorted(PLAN.nodes)), max_size=3)),
    st.builds(lambda v: {"kind": v}, st.sampled_from(sorted(ALL_KINDS))),
    st.builds(lambda v: {"counter": v}, st.integers(0, 10**6)),
    st.builds(lambda v: {"sender": v}, st.sampled_from(TEAM[1:])),
    st.just({}))
steps = st.one_of(
    st.tuples(st.just("message"), st.integers(0, len(TO_ME) - 1), changes),
    st.tuples(st.just("tick"), st.floats(0.0, 12.0)),
    st.tuples(st.just("allocate"), st.integers(0, 6), st.sampled_from(sorted(PLAN.nodes)),
              st.lists(names, max_size=3)),
    st.tuples(st.just("vote"), st.integers(0, 6), st.sampled_from(sorted(PLAN.nodes))),
    st.tuples(st.just("error"), st.integers(0, 6)),
    st.tuples(st.just("exit"), st.integers(0, 4), st.sampled_from([0, 1, -9])))


def step(engine: Engine, now: float, what: tuple) -> None:
    kind = what[0]
    if kind == "message":
        msg = TO_ME[what[1]]
        engine.on_message(TeamMsg(**{**msg.__dict__, **what[2]}), now)
    elif kind == "tick":
        engine.on_tick(now + what[1])
    elif kind == "allocate":
        engine.on_allocate_answer(what[1], what[2], [ME] + what[3], "", now)
    elif kind == "vote":
        engine.on_vote_answer(what[1], what[2], "", now)
    elif kind == "error":
        engine.on_method_error(what[1], "fuzzed", now)
    elif kind == "exit" and engine.stack:
        entry = engine.stack[min(what[1], len(engine.stack) - 1)]
        engine.on_behavior_exit(entry.ident, what[2], now)


@given(st.sampled_from(STARTS), st.lists(steps, min_size=1, max_size=25))
def test_every_phase_keeps_a_stack_of_this_robot_whatever_arrives(start, batch):
    phase, index = start
    began, original = COPIES_BY_PHASE[phase][index]
    engine = copy.deepcopy(original)
    assert stack_problems(engine) == [], f"as recorded in {phase}"
    now = began
    for n, what in enumerate(batch):
        now += 0.01
        step(engine, now, what)
        assert stack_problems(engine) == [], f"{phase} copy {index}, step {n}: {what}"
