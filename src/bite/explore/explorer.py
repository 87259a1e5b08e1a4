"""Every interleaving, to a bound: the states a few real engines can reach, breadth first.

From each state of a World (bite.explore.world) every choice a real run could make is
taken in a copy of it: any message in flight delivered next (datagrams: any order), a
method call answered, a robot's next deadline come (early or late against the others'),
and, within their budgets, a message lost or a robot killed. States are told apart by
their digest: every engine's snapshot (bite.engine.snapshot), the messages in flight as
a multiset, the calls, the dead and the clock; one reached again is not explored again.
Nothing else cuts the space yet (no symmetry, no partial-order reduction), so what a
bound leaves uncovered is said (`Report.complete`).

Checked in every state reached:
- no exception: any input to any engine that raises is a violation;
- agreement: two robots that completed the same barrier did so with the same outcome
  (members counted, candidates, facts), as long as no robot has declared another failed
  (a declaration lets a part of the team go on without the rest, by design).
A violation is reported with the steps that led to it, in order.
"""
from __future__ import annotations

import collections
import copy
import hashlib
import time
from dataclasses import dataclass, field
from typing import Deque, Dict, List, Optional, Set, Tuple

from bite.explore.world import World

Step = Tuple[str, ...]      # ("deliver", i) ... as the world's methods take them


@dataclass(frozen=True)
class Bounds:
    depth: int = 30            # steps from the start
    losses: int = 0            # messages lost, at most, on a path
    kills: int = 0             # robots killed, at most, on a path
    budget: float = 60.0       # seconds of exploring
    states: int = 1_000_000    # states kept, at most


@dataclass(frozen=True)
class Violation:
    prop: str                  # the property's name
    detail: str
    trace: Tuple[str, ...]     # the steps from the start, as a person reads them


@dataclass
class Report:
    states: int = 0
    transitions: int = 0
    depth: int = 0
    complete: bool = True      # every state within the depth bound was explored (not cut
                               # short by the time budget or the number of states)
    violations: List[Violation] = field(default_factory=list)

    def line(self) -> str:
        return (f"explored {self.states} states ({self.transitions} transitions, depth "
                f"{self.depth}): {len(self.violations)} violations")


@dataclass
class _Node:
    world: World
    trace: Tuple[str, ...]
    losses: int
    kills: int


def explore(start: World, bounds: Bounds = Bounds(), first_only: bool = True) -> Report:
    """Breadth first from `start` (started already) within `bounds`."""
    report = Report()
    began = time.monotonic()
    seen: Set[str] = {state_key(start)}
    queue: Deque[_Node] = collections.deque([_Node(start, (), 0, 0)])
    report.states = 1
    while queue:
        if time.monotonic() - began > bounds.budget or len(seen) >= bounds.states:
            report.complete = False
            break
        node = queue.popleft()
        if len(node.trace) >= bounds.depth:
            continue        # the depth bound: what lies beyond is not asked for
        for step in _choices(node, bounds):
            world = copy.deepcopy(node.world, {id(node.world.plan): node.world.plan})
            said = describe(world, step)
            trace = node.trace + (said,)
            report.transitions += 1
            try:
                take(world, step)
            except Exception as error:  # noqa: BLE001 - any exception is the finding
                report.violations.append(Violation(
                    "no exception", f"{type(error).__name__}: {error}", trace))
                if first_only:
                    return report
                continue
            key = state_key(world)
            if key in seen:
                continue
            seen.add(key)
            report.states += 1
            report.depth = max(report.depth, len(trace))
            broken = agreement(world)
            if broken is not None:
                report.violations.append(Violation("agreement", broken, trace))
                if first_only:
                    return report
                continue
            queue.append(_Node(world, trace, node.losses + (step[0] == "lose"),
                               node.kills + (step[0] == "kill")))
    return report


def _choices(node: _Node, bounds: Bounds) -> List[Step]:
    world = node.world
    steps: List[Step] = [("answer", str(i)) for i in range(len(world.calls))]
    steps += [("deliver", str(i)) for i in _distinct(world)]
    live = [r for r in world.team if r not in world.dead]
    steps += [("tick", r) for r in live if r not in world.halted]
    if node.losses < bounds.losses:
        steps += [("lose", str(i)) for i in _distinct(world)]
    if node.kills < bounds.kills and len(live) > 1:
        steps += [("kill", r) for r in live]
    return steps


def _distinct(world: World) -> List[int]:
    """One index per distinct message in flight (two copies of one lead to one state)."""
    first: Dict[Tuple[str, str, str], int] = {}
    for index, flight in enumerate(world.flights):
        first.setdefault((flight.sender, flight.receiver, repr(flight.msg)), index)
    return sorted(first.values())


def take(world: World, step: Step) -> None:
    verb, arg = step
    if verb == "deliver":
        world.deliver(int(arg))
    elif verb == "lose":
        world.lose(int(arg))
    elif verb == "answer":
        world.answer(int(arg))
    elif verb == "tick":
        world.tick(arg)
    elif verb == "kill":
        world.kill(arg)
    else:
        raise ValueError(f"unknown step {step}")


def describe(world: World, step: Step) -> str:
    """`step` as a person reads it, in the state before it is taken."""
    verb, arg = step
    if verb in ("deliver", "lose"):
        flight = world.flights[int(arg)]
        what = f"{flight.msg.kind} {flight.msg.barrier}".rstrip()
        return f"{verb} {flight.sender}->{flight.receiver} {what}"
    if verb == "answer":
        robot, call = world.calls[int(arg)]
        return f"answer {robot} {type(call).__name__} {getattr(call, 'method', '')}"
    return f"{verb} {arg}"


def state_key(world: World) -> str:
    flights = sorted((f.sender, f.receiver, repr(f.msg)) for f in world.flights)
    parts = ([world.engines[r].digest() for r in world.team], flights,
             [(r, repr(c)) for r, c in world.calls], sorted(world.dead), round(world.now, 6))
    return hashlib.sha256(repr(parts).encode("utf-8")).hexdigest()


def agreement(world: World) -> Optional[str]:
    """Two robots that completed one barrier two ways, while nobody held anyone failed."""
    if any(world.engines[r].failed for r in world.team):
        return None
    books = {r: world.engines[r].rendezvous.book.completed() for r in world.team}
    for a in world.team:
        for b in world.team:
            if a >= b:
                continue
            for ident, outcome in books[a].items():
                other = books[b].get(ident)
                if other is not None and other != outcome:
                    return (f"barrier {ident}: {a} decided from {outcome.team} "
                            f"{outcome.candidates}, {b} from {other.team} {other.candidates}")
    return None
