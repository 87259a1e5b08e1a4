"""The fault-free fair continuation of a World, as steps the explorer also takes: from
any state, what a healthy run does next. Calls are answered, then messages delivered in
the order sent, then a behaviour that can finish its work does (in team order), then the
earliest deadline of any live robot comes. Behaviours finish only while the team is
settled (`settled`: nobody held failed, restarted and waiting to be taken back, or at a
merge): in a run where a part's behaviours outpace the merge, the parts finish apart, as
designed (docs/failures.md); the continuation asks whether the team heals. Each of these is one of the explorer's own
choices in that state (bite.explore.explorer), so the continuation of a state it
expanded passes through a state it reached: checking the continuation from the states it
did not expand covers the rest."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, List, Optional, Tuple

from bite.engine import JOINING
from bite.team.barriernames import parse_merge

from bite.explore.steps import Step, describe, take
from bite.explore.world import World

STEPS = 20_000      # fair steps at most, whatever the horizon


@dataclass
class FairEnd:
    world: World                              # where the continuation ended
    steps: int
    took: float = 0.0                         # virtual seconds it ran
    stuck: Tuple[str, ...] = ()               # live robots not halted at the horizon
    broken: Optional[Tuple[str, str]] = None  # a safety property broken on the way


def fair_step(world: World) -> Optional[Step]:
    """What a fault-free run does next in `world`; None once every live robot has
    halted and nothing is in flight."""
    if world.calls:
        return ("answer", "0" if world.runs_method(0) else "0/0")
    if world.flights:
        return ("deliver", "0")
    live = [r for r in world.team if r not in world.dead]
    if settled(world, live):
        # behaviours take time: a team that is apart is one again (or has found the
        # teammate gone) before the next one finishes its work
        for robot in live:
            if world.knowing and not announced(world, robot):
                continue        # its teammates' knowledge bases have not heard yet
            if world.telling(robot) is not None:
                return ("tell", robot)
            if world.finishing(robot) is not None:
                return ("finish", robot)
    waiting = [r for r in live if r not in world.halted]
    if not waiting:
        return None
    return ("tick", min(waiting, key=lambda r: (world.deadline(r), r)))


def announced(world: World, robot: str) -> bool:
    """Whether the knowledge base of each live teammate has heard (from heartbeats) of
    every entry `robot` runs: in the fair continuation of a world that runs them, a
    behaviour takes longer than that before it tells or finishes."""
    return all(ident in world.knowing[other].kb.peer_entries.get(robot, {})
               for other in world.team if other != robot and other not in world.dead
               for ident in world.running[robot])


def settled(world: World, live: List[str]) -> bool:
    """Whether the team is one: no live robot holds a live teammate failed, waits to be
    taken back (JOINING, restarted) or waits at a merge."""
    for robot in live:
        engine = world.engines[robot]
        barrier = engine.rendezvous.open
        if engine.failed - set(world.dead) or engine.phase == JOINING or (
                barrier is not None and barrier.outcome is None and
                parse_merge(barrier.ident) is not None):
            return False
    return True


def continue_fairly(start: World, horizon: float,
                    check: Optional[Callable[[World], Optional[Tuple[str, str]]]] = None,
                    each: Optional[Callable[[World, str], None]] = None) -> FairEnd:
    """The continuation of a copy of `start` for up to `horizon` virtual seconds;
    `check` (a safety check) is asked after every step, and `each` told each step
    taken, in words (bite_sim --replay shows them)."""
    world = start.copy()
    until = world.now + horizon
    count = 0
    for count in range(STEPS):
        step = fair_step(world)
        if step is None:
            return FairEnd(world, count)
        if step[0] == "tick" and world.deadline(step[1]) > until:
            break
        words = describe(world, step) if each is not None else ""
        take(world, step)
        if each is not None:
            each(world, words)
        if check is not None:
            broken = check(world)
            if broken is not None:
                return FairEnd(world, count + 1, broken=broken)
    live = tuple(r for r in world.team if r not in world.dead and r not in world.halted)
    return FairEnd(world, count + 1, world.now - start.now,
                   stuck=live or ("nobody (messages for ever)",))


SETTLE = 10.0       # virtual seconds the knowledge bases run on after the team halted


def settle_knowledge(world: World, seconds: float = SETTLE) -> None:
    """The knowledge bases of the live robots run on alone for `seconds` (the main
    nodes halted; KnowledgeBase.py's nodes do not stop with them): what is in flight is
    delivered, in order, and each knowledge base's deadlines come (its digests, the
    NACKs and ACKs they call for), so what a lost message left out is asked for again.
    Ten digest periods: a version lost once is back within two."""
    until = world.now + seconds
    for _count in range(STEPS):
        if world.flights:
            world.deliver(0)
            continue
        live = [r for r in world.team if r not in world.dead and r in world.knowing]
        if not live:
            return
        robot = min(live, key=lambda r: (world.knowing[r].kb.next_deadline(), r))
        if world.knowing[robot].kb.next_deadline() > until:
            return
        world.tick_knowledge(robot)
