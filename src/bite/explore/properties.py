"""What must hold in every state the explorer reaches (docs/guarantees.md states each,
with its assumptions). Each property is a function of a World that returns what is wrong,
in a sentence, or None; the explorer names the property beside the steps that led there.

The safety properties look at one state. Liveness looks at the run that follows one: the
fault-free fair continuation (bite.explore.fair), which must end with every live robot
halted within a bound of virtual time, and, when no robot died, as one team; in a
world that runs the knowledge bases, with each fact version in every teammate's once
they have settled ("knowledge").
"""
from __future__ import annotations

from typing import Callable, Dict, FrozenSet, List, Optional, Set, Tuple

from bite.engine import HALTED
from bite.knowledge.facts import TRUE
from bite.team.barriernames import ROOT, parse_merge
from bite.explore.fair import STEPS, FairEnd, continue_fairly, settle_knowledge
from bite.explore.knowing import missing
from bite.explore.world import World

Property = Callable[[World], Optional[str]]


def agreement(world: World) -> Optional[str]:
    """Two robots that completed one barrier two ways, though no robot decided it (from
    READYs, or by adopting another's COMMIT) while any robot of the team held one of those
    involved (the two, and the members of either outcome) failed. The weaker of the two
    forms (docs/guarantees.md says why): a declaration lets a part decide without the
    rest, by design, and one robot's declaration reaches the others in its READY, which a
    teammate may count just before it is withdrawn; the parts heal by merging, which the
    "one team" property checks."""
    books = {r: world.engines[r].rendezvous.book.completed() for r in world.team}
    for a in world.team:
        for b in world.team:
            if a >= b:
                continue
            for ident, outcome in books[a].items():
                other = books[b].get(ident)
                if other is None or other == outcome:
                    continue
                involved = {a, b, *outcome.team, *other.team}
                held = set().union(*(world.decided[r].get(ident, ()) for r in world.team))
                if any(x in involved and y in involved for x, y in held):
                    continue
                return (f"barrier {ident}: {a} decided from {outcome.team} "
                        f"{outcome.candidates}, {b} from {other.team} {other.candidates}")
    return None


def under(plan, node: str) -> FrozenSet[str]:
    """The nodes that may run directly above `node` on a stack: its children and what
    follows them in sequence (a follower replaces its predecessor under one parent)."""
    found: Set[str] = set()
    todo = list(plan.children.get(node, ()))
    while todo:
        child = todo.pop()
        if child not in found:
            found.add(child)
            todo.extend(plan.followers.get(child, ()))
    return frozenset(found)


def stack(world: World) -> Optional[str]:
    """Each behaviour a robot runs is of an entry on its stack whose team holds it, and
    what it runs is one chain of the plan: each entry under the one below it (a child,
    or a follower of one), never two entries under one."""
    for robot in world.team:
        if robot in world.dead:
            continue
        engine = world.engines[robot]
        positions = {e.ident: i for i, e in enumerate(engine.stack)}
        running = list(world.running[robot].values())
        for entry in running:
            if entry.ident not in positions:
                return f"{robot} runs {entry.node} ({entry.ident}), not on its stack"
            if robot not in entry.team:
                return f"{robot} runs {entry.node} for {entry.team}, a team without it"
        chain = sorted(running, key=lambda e: positions[e.ident])
        for below, above in zip(chain, chain[1:]):
            if positions[above.ident] == positions[below.ident] or \
                    above.node not in under(world.plan, below.node):
                return (f"{robot} runs {above.node} above {below.node}, not under it"
                        f" (running {[e.node for e in chain]})")
    return None


def chosen(world: World) -> Optional[str]:
    """Each entry a robot runs that a barrier's decision pushed is of one of the
    candidates that barrier decided from, and its preconditions held in the facts it
    decided from (a vote or an allocation never goes outside them). A merge at the root
    is the exception the algorithm makes: a part goes on with the root-chain node it ran
    already, whatever holds now."""
    for robot in world.team:
        if robot in world.dead:
            continue
        book = world.engines[robot].rendezvous.book
        for entry in world.running[robot].values():
            outcome = book.outcome(entry.origin) if entry.origin else None
            if outcome is None or not outcome.candidates:
                continue
            if entry.node not in outcome.candidates:
                return (f"{robot} runs {entry.node}, pushed by {entry.origin} whose "
                        f"candidates were {list(outcome.candidates)}")
            merge = parse_merge(entry.origin)
            if merge is not None and merge.entry == ROOT:
                continue
            true = {f.key for f in outcome.facts if f.value == TRUE}
            unmet = [k for k in world.plan.nodes[entry.node].preconds if k not in true]
            if unmet:
                return (f"{robot} runs {entry.node}, pushed by {entry.origin} though "
                        f"{', '.join(unmet)} did not hold in the facts it decided from")
    return None


def handed_once(world: World) -> Optional[str]:
    """No behaviour is handed one fact version twice by its knowledge base (a world
    that runs them: bite.explore.knowing)."""
    return next((k.twice for k in world.knowing.values() if k.twice), None)


def reached(world: World) -> Optional[str]:
    """Each fact version a behaviour wrote is in the knowledge base of every teammate
    that must have it (a condition's: all of them; another key's: those it is owed to,
    bite.explore.knowing.owe), when both are alive and neither holds the other failed
    (asked of a world whose knowledge bases have settled:
    bite.explore.fair.settle_knowledge)."""
    conditions = world.plan.condition_keys()
    for fact in world.facts:
        writer = fact.origin
        if writer in world.dead:
            continue
        for robot in world.team:
            if robot == writer or robot in world.dead or \
                    robot in world.engines[writer].failed or \
                    writer in world.engines[robot].failed or \
                    (fact.key not in conditions and
                     fact.ident not in world.knowing[robot].owed):
                continue
            lacks = missing(world.knowing[robot], fact)
            if lacks is not None:
                return lacks
    return None


SAFETY: Dict[str, Property] = {"agreement": agreement, "stack": stack, "chosen": chosen,
                               "knowledge once": handed_once}


def safety(world: World) -> Optional[Tuple[str, str]]:
    """The first safety property `world` breaks, as (name, what), or None."""
    for name, check in SAFETY.items():
        broken = check(world)
        if broken is not None:
            return name, broken
    return None


def liveness(world: World, horizon: float,
             each: Optional[Callable[[World, str], None]] = None
             ) -> Optional[Tuple[str, str]]:
    """From `world` (left as it was), the fault-free fair continuation ends within
    `horizon` virtual seconds with every live robot halted ("liveness"), and, if no robot
    died, with nobody holding a teammate failed ("one team"), every robot having finished
    the plan (a robot started again is not held to it by, nor holds it of, a teammate
    that halted before anything of its new start reached it: nobody was there to take
    it back, and it finishes apart, as designed); and, the knowledge bases settled, each fact version written in each live
    teammate's ("knowledge")."""
    end: FairEnd = continue_fairly(world, horizon, safety, each)
    if end.stuck:
        who = ", ".join(f"{r} (running {' '.join(end.world.nodes_running(r)) or 'nothing'})"
                        if r in end.world.running else r for r in end.stuck)
        return "liveness", (f"{who} not halted after {end.steps} fair steps, "
                            f"{end.took:.1f} s (the bound: {horizon:g} s, {STEPS} steps)")
    if end.broken is not None:
        return end.broken
    if world.knowing:
        settle_knowledge(end.world)
        lacks = reached(end.world)
        if lacks is not None:
            return "knowledge", lacks
    if not world.dead:
        apart = _apart(end.world)
        if apart:
            return "one team", apart
    return None


def _apart(world: World) -> str:
    """How the robots of a world where nobody died did not end as one team ("" if they
    did)."""
    said: List[str] = []
    for robot in world.team:
        engine = world.engines[robot]
        held = sorted(m for m in engine.failed if (robot, m) not in world.unheard
                      and (m, robot) not in world.unheard)
        if held:
            said.append(f"{robot} ended holding {held} failed")
        halt = world.halted.get(robot)
        if engine.phase != HALTED or halt is None or not halt.ok:
            said.append(f"{robot} ended {halt.cause if halt else engine.phase}")
    return "; ".join(said)
