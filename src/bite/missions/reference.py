"""A reference interpreter of BITE's algorithm for generated missions (bite.missions.generate).

It is written apart from the engine and the generator (it imports nothing of bite: it
reads a mission through the plain description below, Mission) and as plainly as the algorithm's lines, so that the two can disagree: each
robot is a Python generator that runs lines 0-44 on its own stack, and a scheduler moves
time from one behaviour delay to the next. There is no network: knowledge W is one
shared dictionary (every INFORM has arrived at once), waitForTeam is a rendezvous of the
sub-team's members at the same point of the same stack, and a decision takes no time.

What it gives, per robot: the entries it started, in order, as (node, team, params); and
whether it halted. Where the port documents a choice the algorithm leaves open, the
reference follows it:
- an entry without termination conditions never terminates (TEST of an empty set of
  conditions would otherwise end it at once);
- a plan node with children none of whose preconditions hold runs as a leaf;
- popping stops each popped entry at once (lines 27-28), not at the next expansion;
- an entry whose termination conditions already hold when it is pushed is popped there,
  before it starts (the monitoring test of line 26 comes before the start of line 16).
"""
from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Generator, List, Mapping, Optional, Protocol, \
    Sequence, Tuple

Run = Tuple[str, Tuple[str, ...], str]            # (node, team, params)


class NodeDescription(Protocol):
    """One plan node of a mission, as bite.missions.generate.NodeSpec describes it."""

    name: str
    children: Tuple[str, ...]
    followers: Tuple[str, ...]
    preconds: Tuple[str, ...]
    termconds: Tuple[str, ...]
    delay: Optional[float]
    writes: Tuple[Tuple[str, str], ...]
    allocate: str
    vote: str


class Mission(Protocol):
    """The plain description of a mission the reference reads (bite.missions.generate.Mission
    is one): it imports nothing of the generator, so that it stays independent of what
    it checks."""

    robots: Tuple[str, ...]
    nodes: Tuple[NodeDescription, ...]          # the root first
    initial: Tuple[Tuple[str, str], ...]

    def node(self, name: str) -> NodeDescription: ...

    def by_name(self) -> Mapping[str, NodeDescription]: ...

    def method(self, name: str) -> Callable[..., Any]: ...


@dataclass
class _Entry:
    node: str
    team: Tuple[str, ...]
    params: str
    place: Tuple[object, ...]       # where it stands: the stack below it, for barriers


@dataclass(frozen=True)
class _Barrier:
    place: Tuple[object, ...]
    team: Tuple[str, ...]


@dataclass(frozen=True)
class _Monitor:
    pass


@dataclass
class ReferenceRun:
    runs: Dict[str, List[Run]]
    halted: Dict[str, bool]
    calls: List[Tuple[str, Tuple[str, ...], Tuple[str, ...]]]   # (method, nodes, team)
    end: float                                                     # last event, seconds
    decisions: int


@dataclass
class _World:
    mission: Mission
    W: Dict[str, str]
    now: float = 0.0
    timers: List[Tuple[float, int, str, int]] = field(default_factory=list)
    seq: "itertools.count[int]" = field(default_factory=itertools.count)
    running: Dict[str, Dict[int, _Entry]] = field(default_factory=dict)
    runs: Dict[str, List[Run]] = field(default_factory=dict)
    calls: List[Tuple[str, Tuple[str, ...], Tuple[str, ...]]] = field(default_factory=list)
    decisions: int = 0

    def test(self, conditions: Sequence[str]) -> bool:
        """TEST: every condition's key holds the string True (unknown keys do not)."""
        return all(self.W.get(c) == "True" for c in conditions)

    def start(self, robot: str, entry: _Entry) -> None:
        """START: the behaviour writes its start keys now, its ends after its delay."""
        spec = self.mission.node(entry.node)
        handle = next(self.seq)
        self.running[robot][handle] = entry
        self.runs[robot].append((entry.node, entry.team, entry.params))
        for key, value in spec.writes:
            self.W[key] = value
        if spec.delay is not None:
            heapq.heappush(self.timers, (self.now + spec.delay, handle, robot, handle))

    def stop(self, robot: str, entry: _Entry) -> None:
        for handle, running in list(self.running[robot].items()):
            if running is entry:
                del self.running[robot][handle]

    def is_running(self, robot: str, entry: _Entry) -> bool:
        return any(running is entry for running in self.running[robot].values())


def _entry(S: List[_Entry], b: str, R: Tuple[str, ...], v: str) -> _Entry:
    return _Entry(b, R, v, tuple((e.node, e.team) for e in S) + ((b, R),))


def _terminated(world: _World, S: List[_Entry]) -> List[_Entry]:
    nodes = world.mission.by_name()
    return [e for e in S if nodes[e.node].termconds and world.test(nodes[e.node].termconds)]


def _expand(world: _World, robot: str, S: List[_Entry], b: str, R: Tuple[str, ...],
            v: str) -> Generator[object, None, None]:
    """Lines 4-13 for one robot: push b, and expand while nothing terminated."""
    mission = world.mission
    nodes = mission.by_name()
    S.append(_entry(S, b, R, v))                                  # 4
    while not _terminated(world, S) and nodes[b].children:        # 5
        A = nodes[b].children                                     # 6
        C = [a for a in A if world.test(nodes[a].preconds)]       # 7
        yield _Barrier(("expand", S[-1].place), R)                # 8-10 (W is shared)
        C = [a for a in A if world.test(nodes[a].preconds)]       # 11
        if not C:
            break                                                 # runs as a leaf
        world.calls.append((nodes[b].allocate, tuple(C), R))
        world.decisions += 1
        answer = mission.method(nodes[b].allocate)(C, R, robot)   # 12
        b, R, v = answer.node, tuple(sorted(answer.team)), answer.params
        S.append(_entry(S, b, R, v))                              # 13


def _robot(world: _World, robot: str) -> Generator[object, None, None]:
    """Lines 0-44 for one robot; `yield` is waiting (for the team, or in monitoring)."""
    mission = world.mission
    nodes = mission.by_name()

    def terminated() -> List[_Entry]:
        return _terminated(world, S)

    v = ""                                                        # 0
    S: List[_Entry] = []                                          # 1
    b = mission.nodes[0].name                                     # 2
    T: List[_Entry] = []                                          # 3
    R = tuple(sorted(mission.robots))
    goto = 4
    while True:
        if goto == 4:
            yield from _expand(world, robot, S, b, R, v)          # 4-13
            if not terminated():
                for t in T:                                       # 14
                    if t not in S:
                        world.stop(robot, t)
                for s in S:                                       # 16
                    if not world.is_running(robot, s):
                        world.start(robot, s)
                T = []                                            # 18
        E = terminated()                                          # 19
        while not E:                                              # 20
            yield _Monitor()                                      # 21-25
            E = terminated()                                      # 26
        while E:                                                  # 27
            e = S.pop()                                           # 28
            T.append(e)
            world.stop(robot, e)
            if e in E:                                            # 30
                E.remove(e)
        A = nodes[e.node].followers                               # 33
        R = e.team
        C = [a for a in A if world.test(nodes[a].preconds)]      # 34
        yield _Barrier(("next", e.place), R)                      # 35-37
        C = [a for a in A if world.test(nodes[a].preconds)]      # 38
        if C:                                                     # 39
            world.calls.append((nodes[e.node].vote, tuple(C), R))
            world.decisions += 1
            choice = mission.method(nodes[e.node].vote)(C, R, robot)   # 40
            b, v = choice.node, choice.params
            goto = 4                                              # 41
            continue
        if S:                                                     # 42
            goto = 19
            continue
        return                                                    # 44: Halt


def run_reference(mission: Mission, horizon: float = 1e6) -> ReferenceRun:
    """Every robot's run of `mission`: what each starts, in order, and whether it halts."""
    robots = tuple(sorted(mission.robots))
    world = _World(mission, dict(mission.initial))
    world.running = {r: {} for r in robots}
    world.runs = {r: [] for r in robots}
    programs = {r: _robot(world, r) for r in robots}
    waiting: Dict[str, Optional[object]] = {}
    end = 0.0

    def advance(robot: str) -> None:
        try:
            waiting[robot] = next(programs[robot])
        except StopIteration:
            waiting[robot] = None

    def settle() -> None:
        """Let robots go on until each waits for its team or for a condition."""
        changed = True
        while changed:
            changed = False
            before = dict(world.W)
            for robot in robots:
                if isinstance(waiting[robot], _Monitor):
                    advance(robot)       # re-tests its termination conditions
                    changed |= not isinstance(waiting[robot], _Monitor)
            for robot in robots:
                request = waiting[robot]
                if isinstance(request, _Barrier) and all(
                        waiting.get(m) == request for m in request.team):
                    for member in request.team:     # waitForTeam: all of R are here
                        advance(member)
                    changed = True
                    break
            changed |= world.W != before

    for robot in robots:
        advance(robot)
    settle()
    while world.timers:
        when, _n, robot, handle = heapq.heappop(world.timers)
        if when > horizon:
            break
        entry = world.running[robot].get(handle)
        if entry is None:
            continue                      # stopped before its delay expired
        world.now = end = when
        for key in mission.node(entry.node).termconds:
            world.W[key] = "True"
        settle()
    return ReferenceRun(world.runs, {r: waiting[r] is None for r in robots}, world.calls,
                        end, world.decisions)
