"""Every interleaving, to a bound: the states a few real engines can reach, breadth first.

From each state of a World (bite.explore.world) every choice a real run could make is
taken in a copy of it: any message in flight delivered next (datagrams: any order), a
method call answered, a behaviour finishing its work (writing what its termination
reads), a robot's next deadline come (early or late against the others'), and, within
their budgets, a message lost or a robot killed. States are told apart by their digest:
every engine's snapshot (bite.engine.snapshot), the messages in flight as a multiset,
the calls, what the robots run, the keys written, the dead and the clock; one reached
again is not explored again. Nothing else cuts the space yet (no symmetry, no
partial-order reduction), so what a bound leaves uncovered is said (`Report.complete`).

Checked (bite.explore.properties): in every state reached, no exception, agreement, the
stack and the choices; from every state at the depth bound, liveness and one team (its
fault-free fair continuation, bite.explore.fair, whose steps are among the choices here,
so the continuation of every state expanded passes through one checked). A violation is
reported with the steps that led to it, in order.
"""
from __future__ import annotations

import collections
import copy
import hashlib
import time
from dataclasses import dataclass, field
from typing import Deque, Dict, List, Optional, Set, Tuple

from bite.explore.properties import liveness, safety
from bite.explore.steps import Step, describe, take
from bite.explore.world import World


@dataclass(frozen=True)
class Bounds:
    depth: int = 30            # steps from the start
    losses: int = 0            # messages lost, at most, on a path
    kills: int = 0             # robots killed, at most, on a path
    budget: float = 60.0       # seconds of exploring
    states: int = 1_000_000    # states kept, at most
    horizon: float = 120.0     # virtual seconds the fair continuation may take to end
    liveness: bool = True      # whether to check the states at the depth bound for it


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
    continued: int = 0         # states at the depth bound whose continuation was checked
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
            # the depth bound: what lies beyond is not explored, but where it leads is
            if bounds.liveness:
                report.continued += 1
                found = liveness(node.world, bounds.horizon)
                if found is not None:
                    report.violations.append(Violation(*found, node.trace))
                    if first_only:
                        return report
            continue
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
            broken = safety(world)
            if broken is not None:
                report.violations.append(Violation(*broken, trace))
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
    steps += [("finish", r) for r in live if world.finishing(r) is not None]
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


def state_key(world: World) -> str:
    flights = sorted((f.sender, f.receiver, repr(f.msg)) for f in world.flights)
    parts = ([world.engines[r].digest() for r in world.team], flights,
             [(r, repr(c)) for r, c in world.calls],
             [sorted(world.running[r]) for r in world.team], sorted(world.written),
             sorted(world.dead), round(world.now, 6))
    return hashlib.sha256(repr(parts).encode("utf-8")).hexdigest()
