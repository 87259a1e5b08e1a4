"""Every interleaving, to a bound: the states a few real engines can reach, breadth first.

From each state of a World (bite.explore.world) every choice a real run could make is
taken in a copy of it: any message in flight delivered next (datagrams: any order; with
`in_order`, as the topic's TCP links deliver, the first of each link), a
method call answered (each way its contract allows, for a method the world does not run), a behaviour finishing its work (writing what its termination
reads), a robot's next deadline come (early or late against the others'), in a world that
runs the knowledge bases a behaviour telling what it found, and, within
their budgets, a message lost or duplicated, a robot killed or a dead one started again. States are told apart by their digest:
every engine's snapshot (bite.engine.snapshot), the messages in flight as a multiset,
the calls, what the robots run, the facts written, the dead and the clock; one reached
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
import hashlib
import time
from dataclasses import dataclass, field
from typing import Deque, Dict, List, Set, Tuple

from bite.explore.properties import liveness, safety
from bite.explore.steps import Step, describe, take
from bite.explore.world import World

LIVENESS_SHARE = 0.75   # of the budget for exploring when liveness is checked; the rest
                        # checks the continuations of the states left unexpanded


@dataclass(frozen=True)
class Bounds:
    depth: int = 30            # steps from the start
    losses: int = 0            # messages lost, at most, on a path
    kills: int = 0             # robots killed, at most, on a path
    duplicates: int = 0        # messages duplicated, at most, on a path
    restarts: int = 0          # dead robots started again, at most, on a path
    in_order: bool = False     # each link delivers in the order sent (the topic, TCP)
    budget: float = 60.0       # seconds of exploring
    states: int = 1_000_000    # states kept, at most
    horizon: float = 120.0     # virtual seconds the fair continuation may take to end
    liveness: bool = True      # whether to check the states at the depth bound for it


@dataclass(frozen=True)
class Violation:
    prop: str                  # the property's name
    detail: str
    trace: Tuple[str, ...]     # the steps from the start, as a person reads them
    steps: Tuple[Step, ...] = ()   # ... and as the world takes them


@dataclass
class Report:
    states: int = 0
    transitions: int = 0
    depth: int = 0
    complete: bool = True      # every state within the depth bound was explored (not cut
                               # short by the time budget or the number of states)
    frontier: int = 0          # states left unexpanded (the depth bound, or the budget)
    continued: int = 0         # ... of which the continuation was checked
    violations: List[Violation] = field(default_factory=list)

    def line(self) -> str:
        return (f"explored {self.states} states ({self.transitions} transitions, depth "
                f"{self.depth}): {len(self.violations)} violations")

    def covered(self) -> str:
        """What the bounds left out, in a sentence ("" when nothing)."""
        said = []
        if not self.complete:
            said.append("the budget ended the search before the depth bound")
        if self.continued < self.frontier:
            said.append(f"liveness was checked from {self.continued} of the "
                        f"{self.frontier} states left unexpanded")
        return "; ".join(said)


@dataclass
class _Node:
    world: World
    trace: Tuple[str, ...]
    steps: Tuple[Step, ...]
    losses: int = 0
    kills: int = 0
    duplicates: int = 0
    restarts: int = 0

    def faults(self) -> Tuple[int, int, int, int]:
        """The faults taken on the way here: a state reached with more of the budget
        left is another state (it has more ahead of it)."""
        return self.losses, self.kills, self.duplicates, self.restarts

    def after(self, world: World, trace: Tuple[str, ...], steps: Tuple[Step, ...],
              verb: str) -> "_Node":
        """The node `verb` led to, its faults counted."""
        return _Node(world, trace, steps, self.losses + (verb == "lose"),
                     self.kills + (verb == "kill"), self.duplicates + (verb == "duplicate"),
                     self.restarts + (verb == "restart"))


def explore(start: World, bounds: Bounds = Bounds(), first_only: bool = True) -> Report:
    """Breadth first from `start` (started already) within `bounds`. With liveness
    asked for, a quarter of the budget is kept for the states the rest leaves
    unexpanded (the frontier): their continuations are checked, in breadth-first order,
    as far as it goes (`Report.continued` of `Report.frontier`)."""
    report = Report()
    began = time.monotonic()
    explore_until = began + bounds.budget * (LIVENESS_SHARE if bounds.liveness else 1.0)
    seen: Set[str] = {state_key(start, (0, 0, 0, 0), bounds.in_order)}
    queue: Deque[_Node] = collections.deque([_Node(start, (), ())])
    frontier: List[_Node] = []
    report.states = 1
    while queue:
        if time.monotonic() > explore_until or len(seen) >= bounds.states:
            report.complete = False
            frontier.extend(queue)
            break
        node = queue.popleft()
        if len(node.trace) >= bounds.depth:
            frontier.append(node)  # the depth bound: what lies beyond is not explored
            continue
        for step in _choices(node, bounds):
            world = node.world.copy()
            said = describe(world, step)
            trace, steps = node.trace + (said,), node.steps + (step,)
            report.transitions += 1
            try:
                take(world, step)
            except Exception as error:  # noqa: BLE001 - any exception is the finding
                report.violations.append(Violation(
                    "no exception", f"{type(error).__name__}: {error}", trace, steps))
                if first_only:
                    return report
                continue
            following = node.after(world, trace, steps, step[0])
            key = state_key(world, following.faults(), bounds.in_order)
            if key in seen:
                continue
            seen.add(key)
            report.states += 1
            report.depth = max(report.depth, len(trace))
            broken = safety(world)
            if broken is not None:
                report.violations.append(Violation(*broken, trace, steps))
                if first_only:
                    return report
                continue
            queue.append(following)
    if bounds.liveness:
        _continue_frontier(frontier, began + bounds.budget, bounds, report, first_only)
    return report


def _continue_frontier(frontier: List[_Node], until: float, bounds: Bounds,
                       report: Report, first_only: bool) -> None:
    """Liveness and one team from each state of `frontier`, while time is left."""
    report.frontier = len(frontier)
    for node in frontier:
        if time.monotonic() > until:
            return
        report.continued += 1
        found = liveness(node.world, bounds.horizon)
        if found is not None:
            report.violations.append(Violation(*found, node.trace, node.steps))
            if first_only:
                return


def all_choices(world: World, in_order: bool = False) -> List[Step]:
    """Every step a real run could take in `world`, faults unbounded."""
    return _choices(_Node(world, (), ()), Bounds(losses=1, kills=1, duplicates=1, restarts=1,
                                                 in_order=in_order))


def _choices(node: _Node, bounds: Bounds) -> List[Step]:
    world = node.world
    steps: List[Step] = []
    for index in range(len(world.calls)):
        steps += [("answer", str(index))] if world.runs_method(index) else \
            [("answer", f"{index}/{k}") for k in range(world.answers(index))]
    steps += [("deliver", str(i)) for i in (_heads(world) if bounds.in_order
                                            else _distinct(world))]
    live = [r for r in world.team if r not in world.dead]
    steps += [("finish", r) for r in live if world.finishing(r) is not None]
    steps += [("tell", r) for r in live if world.telling(r) is not None]
    steps += [("tick", r) for r in live if r not in world.halted]
    if node.losses < bounds.losses:
        steps += [("lose", str(i)) for i in _distinct(world)]
    if node.duplicates < bounds.duplicates:
        steps += [("duplicate", str(i)) for i in _distinct(world)]
    if node.kills < bounds.kills and len(live) > 1:
        steps += [("kill", r) for r in live]
    if node.restarts < bounds.restarts:
        steps += [("restart", r) for r in world.dead]
    return steps


def _distinct(world: World) -> List[int]:
    """One index per distinct message in flight (two copies of one lead to one state)."""
    first: Dict[Tuple[str, str, str], int] = {}
    for index, flight in enumerate(world.flights):
        first.setdefault((flight.sender, flight.receiver, repr(flight.msg)), index)
    return sorted(first.values())


def _heads(world: World) -> List[int]:
    """The first message in flight on each link (sender, receiver): what can arrive
    next where each link keeps the order it was sent in."""
    first: Dict[Tuple[str, str], int] = {}
    for index, flight in enumerate(world.flights):
        first.setdefault((flight.sender, flight.receiver), index)
    return sorted(first.values())


def state_key(world: World, faults: Tuple[int, ...], in_order: bool = False) -> str:
    """What tells two states apart: every engine's digest, the messages in flight (a
    multiset), the calls, what the robots run, the facts written, the dead, the clock,
    and the faults taken on the way. In order, the messages of one link stay in the
    order they were sent (a sort by link alone, which keeps it)."""
    flights = [(f.sender, f.receiver, repr(f.msg)) for f in world.flights]
    flights.sort(key=(lambda f: f[:2]) if in_order else None)
    parts = ([world.digest(r) for r in world.team], flights,
             [(r, repr(c)) for r, c in world.calls],
             [sorted(world.running[r]) for r in world.team],
             [(f.clock, f.origin, f.key) for f in world.facts],
             sorted(world.dead), sorted(world.unheard), round(world.now, 6), faults)
    return hashlib.sha256(repr(parts).encode("utf-8")).hexdigest()
