"""Generated missions: random plans, behaviours and strategies, replayable by seed.

The sample is one mission among many. A generated mission has a plan of depth 1-4 with
fan-out 1-4 and 0-3 followers per node, pre- and termination conditions, behaviours that
set conditions after deterministic delays, and an allocation or vote strategy per node
(bite.missions.strategies). `generate(seed)` always gives the same mission.

Missions are built so that what each robot runs does not depend on message timing, only
on the algorithm, which is what lets the simulation be compared with the reference
interpreter exactly:
- a precondition is either a static fact (set at the start, never changed) or, for a
  follower with one predecessor, a `go_` key that the predecessor's behaviour sets as it
  starts, on every member, long before the predecessor ends;
- the only other keys are termination keys, each written by its own node's behaviour when
  its delay expires; all entries of one node start at one decision (a node is a child of
  one parent, or the follower of one node), so parallel entries of a node end together;
- a node with children ends only after its subtree has gone quiet: its delay is the
  longest chain below it, with an allowance per decision, plus a margin.
"""
from __future__ import annotations

import itertools
import os
import random
import tempfile
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple
from xml.sax.saxutils import quoteattr

from bite.plan.model import Plan, load_plan
from bite.missions.strategies import Allocation, Strategy, Traitor, Vote

STEP = 1.0      # allowance per decision on a chain (barrier, method, spawn, retries)
MARGIN = 2.0    # a parent's delay beyond its subtree's longest chain
LEAF_DELAYS = (2.0, 2.5, 3.0, 4.0, 5.0)
STATIC_KEYS = ("s0", "s1", "s2")


@dataclass(frozen=True)
class NodeSpec:
    """One plan node and what its behaviour does: at start it writes `writes`; after
    `delay` plan seconds (None: never) it writes True to each of its `termconds`."""

    name: str
    children: Tuple[str, ...] = ()
    followers: Tuple[str, ...] = ()
    preconds: Tuple[str, ...] = ()
    termconds: Tuple[str, ...] = ()
    delay: Optional[float] = None
    writes: Tuple[Tuple[str, str], ...] = ()
    allocate: str = ""
    vote: str = ""

    @property
    def behavior(self) -> str:
        return "B_" + self.name


@dataclass(frozen=True)
class Mission:
    """A whole generated mission: robots, plan, initial facts and methods."""

    seed: int
    robots: Tuple[str, ...]
    nodes: Tuple[NodeSpec, ...]                 # the root first
    initial: Tuple[Tuple[str, str], ...]        # facts the first robot writes at start
    methods: Tuple[Tuple[str, Strategy], ...]   # method name -> strategy

    def node(self, name: str) -> NodeSpec:
        return self.by_name()[name]

    def by_name(self) -> Dict[str, NodeSpec]:
        return {n.name: n for n in self.nodes}

    def method(self, name: str) -> Strategy:
        return dict(self.methods)[name]

    def with_method(self, name: str, strategy: Strategy) -> "Mission":
        return Mission(self.seed, self.robots, self.nodes, self.initial,
                       tuple((n, strategy if n == name else s) for n, s in self.methods))

    def plan_xml(self) -> str:
        lines = ["<data>", "  <nodes>"]
        for node in self.nodes:
            lines.append(f"    <node nodeName={quoteattr(node.name)}>")
            lines.append(f"      <behaviorName>{node.behavior}</behaviorName>")
            lines.append(f"      <allocateMethod>{node.allocate}</allocateMethod>")
            lines.append(f"      <voteMethod>{node.vote}</voteMethod>")
            lines += [f"      <preCond>{c}</preCond>" for c in node.preconds]
            lines += [f"      <termCond>{c}</termCond>" for c in node.termconds]
            lines.append("    </node>")
        lines += ["  </nodes>", "  <heirarchicalEdges>"]
        lines += [f'    <heirarchicalEdge from="{n.name}" to="{c}"/>'
                  for n in self.nodes for c in n.children]
        lines += ["  </heirarchicalEdges>", "  <sequentialEdges>"]
        lines += [f'    <sequentialEdge from="{n.name}" to="{f}"/>'
                  for n in self.nodes for f in n.followers]
        lines += ["  </sequentialEdges>", "</data>", ""]
        return "\n".join(lines)

    def plan(self) -> Plan:
        """The plan as BITE loads it: written to plan.xml and read by bite.plan.model."""
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "plan.xml")
            with open(path, "w", encoding="utf-8") as out:
                out.write(self.plan_xml())
            return load_plan(path)

    def describe(self) -> str:
        """The mission in a few lines, for a failing test's message."""
        text = [f"mission seed {self.seed}: robots {list(self.robots)}, initial "
                f"{dict(self.initial)}"]
        for node in self.nodes:
            text.append(f"  {node.name}: children {list(node.children)} followers "
                        f"{list(node.followers)} pre {list(node.preconds)} term "
                        f"{list(node.termconds)} delay {node.delay} writes "
                        f"{dict(node.writes)} allocate {node.allocate} vote {node.vote}")
        text += [f"  {name}: {strategy}" for name, strategy in self.methods]
        return "\n".join(text)


class _Builder:
    """Grows one random plan within a node budget."""

    def __init__(self, rng: random.Random) -> None:
        self.rng = rng
        self.budget = rng.randint(3, 14)
        self.max_depth = rng.randint(1, 4)
        self.names: List[str] = []
        self.children: Dict[str, List[str]] = {}
        self.followers: Dict[str, List[str]] = {}
        self.preconds: Dict[str, List[str]] = {}
        self.writes: Dict[str, List[Tuple[str, str]]] = {}
        self.ends: Dict[str, bool] = {}

    def new(self) -> str:
        name = f"n{len(self.names)}"
        self.names.append(name)
        for table in (self.children, self.followers, self.preconds, self.writes):
            table[name] = []
        self.budget -= 1
        return name

    def grow(self, name: str, depth: int, chain: int) -> None:
        """Followers of `name` (a chain at most three long), then its own children."""
        rng = self.rng
        for _ in range(rng.choice((0, 0, 1, 1, 2, 3)) if chain < 3 else 0):
            if self.budget <= 0:
                break
            follower = self.new()
            self.followers[name].append(follower)
            if rng.random() < 0.3:
                self.preconds[follower].append(rng.choice(STATIC_KEYS))
            if rng.random() < 0.4:
                key = "go_" + follower
                self.preconds[follower].append(key)
                self.writes[name].append((key, "True" if rng.random() < 0.7 else "False"))
            self.grow(follower, depth, chain + 1)
        self.ends[name] = bool(self.followers[name]) or rng.random() < 0.75
        if depth < self.max_depth and self.budget > 0 and rng.random() < 0.6:
            for _ in range(rng.randint(1, 4)):
                if self.budget <= 0:
                    break
                child = self.new()
                self.children[name].append(child)
                if rng.random() < 0.3:
                    self.preconds[child].append(rng.choice(STATIC_KEYS))
                self.grow(child, depth + 1, 0)


def _delays(builder: _Builder, rng: random.Random) -> Dict[str, Optional[float]]:
    """Each ending node's delay: a leaf's is drawn; a parent's outlasts its subtree."""
    delays: Dict[str, Optional[float]] = {}

    def active(name: str) -> float:
        """How long `name` keeps its subtree busy, at most (its whole life if it ends)."""
        if name not in delays:
            inner = max((chain(c) for c in builder.children[name]), default=0.0)
            if not builder.ends[name]:
                delays[name] = None
                return inner
            delays[name] = (inner + MARGIN) if builder.children[name] else \
                rng.choice(LEAF_DELAYS)
        own = delays[name]
        if own is None:
            return max((chain(c) for c in builder.children[name]), default=0.0)
        return own

    def chain(name: str) -> float:
        after = max((chain(f) for f in builder.followers[name]), default=0.0) \
            if builder.ends[name] else 0.0
        return active(name) + STEP + after

    for name in builder.names:
        active(name)
    return delays


def _strategy_for_allocation(rng: random.Random) -> Allocation:
    kind = rng.choice(("together", "split", "split", "singletons", "last_alone"))
    return Allocation(kind, parts=rng.randint(2, 4), offset=rng.randint(0, 3),
                      skew=rng.randint(0, 3), params=rng.choice(
                          ("none", "shared", "per_robot", "per_robot", "list")))


def _strategy_for_vote(rng: random.Random) -> Vote:
    return Vote(offset=rng.randint(0, 2),
                params=rng.choice(("none", "none", "per_robot", "shared")))


def _robots(rng: random.Random) -> Tuple[str, ...]:
    """2-6 robots, named so that name order is not number order (r10 before r2)."""
    count = rng.choice((2, 3, 3, 4, 5, 6))
    prefix = rng.choice(("r", "w", "robot"))
    return tuple(f"{prefix}{i}" for i in sorted(rng.sample(range(1, 13), count)))


def generate(seed: int) -> Mission:
    """The mission of `seed`: every choice comes from one seeded random source."""
    rng = random.Random(seed)
    builder = _Builder(rng)
    root = builder.new()
    builder.grow(root, 1, 0)
    delays = _delays(builder, rng)
    nodes = []
    methods: List[Tuple[str, Strategy]] = []
    for name in builder.names:
        allocate = f"allocate_{name}" if builder.children[name] else ""
        vote = f"vote_{name}" if builder.followers[name] else ""
        if allocate:
            methods.append((allocate, _strategy_for_allocation(rng)))
        if vote:
            methods.append((vote, _strategy_for_vote(rng)))
        ends = ("done_" + name,) + (("done2_" + name,) if rng.random() < 0.2 else ())
        nodes.append(NodeSpec(
            name, tuple(builder.children[name]), tuple(builder.followers[name]),
            tuple(builder.preconds[name]), ends if builder.ends[name] else (),
            delays[name], tuple(builder.writes[name]), allocate, vote))
    initial = tuple((key, "True" if rng.random() < 0.6 else "False")
                    for key in STATIC_KEYS)
    return Mission(seed, _robots(rng), tuple(nodes), initial, tuple(methods))


def generate_inconsistent(seed: int) -> Tuple[Mission, str, str]:
    """A mission of `seed` with one method made inconsistent (bite.missions.strategies.Traitor):
    (the mission, the method's name, the robot that answers differently). The method is
    one the mission really calls with two robots or more (a vote: with two candidates or
    more), found by running the consistent mission in the reference interpreter."""
    from bite.missions.reference import run_reference     # the reference reads missions, not v.v.
    for attempt in itertools.count():
        mission = generate(seed * 7919 + attempt)
        rng = random.Random(seed * 7919 + attempt)
        calls = [(name, nodes, team) for name, nodes, team in run_reference(mission).calls
                 if len(team) > 1 and (name.startswith("allocate_") or len(nodes) > 1)]
        if not calls:
            continue
        name, _nodes, team = calls[0] if rng.random() < 0.5 else rng.choice(calls)
        robot = rng.choice(sorted(team))
        return mission.with_method(name, Traitor(mission.method(name), robot)), name, robot
    raise AssertionError("unreachable")
