"""A robot's knowledge base in a World that runs them (`World(knowledge=True)`): the real
bite.knowledge.base.KnowledgeBase, what KnowledgeBase.py runs, fed as the simulation
feeds it (the team messages its KnowledgeFeed picks, the engine's running entries when
its StackFeed says they changed, the engine's INFORMs), so that the explorer checks the
knowledge property on the code users run, numbering, NACKs, DIGESTs and ACKs included,
and not on a model of it.

What a behaviour is handed (the knowledge base's Deliver actions) is kept per entry:
a version handed twice to one entry is the "knowledge once" violation, said in a
sentence. The knowledge base of a killed robot keeps what it held but hears nothing
while its robot is dead (what was on its way is lost with the robot), and lives on when
the main node is started again (as roslaunch respawns BITE.py alone): what it missed
comes back by its teammates' digests, or the property says it did not.
"""
from __future__ import annotations

from typing import Collection, Dict, List, Mapping, Optional, Set, Tuple

from bite.knowledge.base import Deliver, KnowledgeBase
from bite.knowledge.facts import Fact
from bite.knowledge.feed import KnowledgeFeed
from bite.knowledge.stackfeed import StackFeed
from bite.plan.model import Plan
from bite.team.messages import Entry


class Knowing:
    """One robot's knowledge base, what feeds it, and what its behaviours were handed."""

    def __init__(self, robot: str, plan: Plan, team: Tuple[str, ...]) -> None:
        self.robot = robot
        self.kb = KnowledgeBase(robot, plan, team)
        self.feed = KnowledgeFeed(robot)
        self.stacks = StackFeed()
        self.handed: Dict[str, Set[Tuple[str, int]]] = {}   # entry: versions handed
        self.twice: Optional[str] = None                    # the first handed twice
        self.started: Dict[str, float] = {}     # entry: when it started (world time)
        self.made: Dict[Tuple[str, int], float] = {}   # own version: when written
        self.owed: Set[Tuple[str, int]] = set()  # versions this one must come to hold

    def hand(self, deliver: Deliver) -> None:
        """The knowledge base hands a version to these entries' behaviours."""
        for entry in deliver.entries:
            got = self.handed.setdefault(entry, set())
            if deliver.fact.ident in got and self.twice is None:
                self.twice = (f"{self.robot}'s behaviour of {entry} was handed "
                              f"{_said(deliver.fact)} twice")
            got.add(deliver.fact.ident)

    def stopped(self, entry: str) -> None:
        """`entry`'s behaviour ended: what it was handed goes with it."""
        self.handed.pop(entry, None)
        self.started.pop(entry, None)

    def main_node_restarted(self) -> None:
        """A new main node: new behaviour processes, a new status to read."""
        self.feed = KnowledgeFeed(self.robot)
        self.stacks = StackFeed()
        self.handed = {}
        self.started = {}


def _said(fact: Fact) -> str:
    return f"{fact.origin}'s {fact.key} := {fact.value} (version {fact.clock})"


def missing(holder: Knowing, fact: Fact) -> Optional[str]:
    """What is wrong if `holder`'s knowledge base lacks `fact`, or None."""
    if holder.kb.store.has(fact):
        return None
    return f"{holder.robot}'s knowledge base never got {_said(fact)}"


def owe(plan: Plan, facts: List[Fact], knowing: Mapping[str, Knowing],
        running: Mapping[str, Mapping[str, Entry]], dead: Collection[str]) -> None:
    """The versions of keys that are not conditions (dependencies.xml's, routed to the
    robots whose behaviours want them) that a teammate's knowledge base now must come
    to hold: those its writer made while, or after, the teammate ran an entry that
    depends on the key, or believed as its own then, once the writer's knowledge base
    has heard of that entry (from the teammate's heartbeats) while it still runs. A
    behaviour that ends before its robot's heartbeat names it is owed nothing: the
    knowledge base routes by what it hears. (Of a World: its plan, the facts written,
    each robot's Knowing, the entries each runs, the dead.)"""
    conditions = plan.condition_keys()
    for fact in facts:
        writer = knowing[fact.origin]
        if fact.key in conditions or fact.origin in dead:
            continue
        believed = writer.kb.store.believed(fact.key) == fact
        for robot, holder in knowing.items():
            if robot == fact.origin or fact.ident in holder.owed:
                continue
            heard = writer.kb.peer_entries.get(robot, {})
            if any(entry.ident in heard and
                   fact.key in plan.dependency_keys(entry.node) and
                   (believed or holder.started.get(entry.ident, 0.0)
                    <= writer.made.get(fact.ident, 0.0))
                   for entry in running[robot].values()):
                holder.owed.add(fact.ident)
