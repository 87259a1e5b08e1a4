"""Allocation and vote strategies of the shapes users write, for generated missions.

Each strategy is what a user's `Allocate.py` or `Vote.py` computes: a deterministic
function of the candidate nodes, the team and the robot whose service answers, returning
that robot's node, sub-team and params (bite.protocols.Assignment / Choice). They cover
what the sample's three methods do not: per-robot params, uneven splits into k sub-teams,
singletons, everyone together, several sub-teams at one node, and votes with params.

`Traitor` wraps a strategy and makes one robot answer differently from what its teammates
compute for it: the inconsistent methods whose disagreements the engine must name.
Strategies are frozen dataclasses, so a generated mission prints and replays exactly.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Sequence, Tuple, Union

from bite.protocols import Assignment, Choice, ProtocolError, ordered_team

PARAM_MODES = ("none", "shared", "per_robot", "list")


def _params(mode: str, node: str, group: int, robot_index: int) -> str:
    """The params a strategy gives: none, one per sub-team, one per robot, or a list."""
    if mode == "shared":
        return f"{node}-group{group}"
    if mode == "per_robot":
        return f"zone-{robot_index}"
    if mode == "list":
        return f"lane-{group},speed-{robot_index % 3}"
    return ""


def chunk_sizes(count: int, parts: int, skew: int) -> List[int]:
    """`count` robots in `parts` sub-teams of uneven sizes (all at least one)."""
    parts = max(1, min(parts, count))
    sizes = [1] * parts
    for extra in range(count - parts):
        sizes[(extra * (skew + 1) + skew) % parts] += 1
    return sizes


@dataclass(frozen=True)
class Allocation:
    """kind: `together` (everyone at one node), `split` (k contiguous sub-teams of uneven
    sizes, sub-team j at candidate j+offset), `singletons` (each robot alone), or
    `last_alone` (the last robot by name alone at the last candidate, the others at the
    first); params by `params` mode."""

    kind: str
    parts: int = 2
    offset: int = 0
    skew: int = 0
    params: str = "none"

    def groups(self, nodes: Sequence[str], team: Sequence[str]
               ) -> List[Tuple[str, Tuple[str, ...]]]:
        """Every sub-team with its node, in order: what each member must answer."""
        ordered = tuple(sorted(set(team)))
        count = len(nodes)
        if self.kind == "together":
            return [(nodes[self.offset % count], ordered)]
        if self.kind == "singletons":
            return [(nodes[(self.offset + i) % count], (r,)) for i, r in enumerate(ordered)]
        if self.kind == "last_alone" and len(ordered) > 1:
            return [(nodes[0], ordered[:-1]), (nodes[-1], ordered[-1:])]
        if self.kind == "last_alone":
            return [(nodes[0], ordered)]
        groups, start = [], 0
        for j, size in enumerate(chunk_sizes(len(ordered), self.parts, self.skew)):
            groups.append((nodes[(self.offset + j) % count], ordered[start:start + size]))
            start += size
        return groups

    def __call__(self, nodes: Sequence[str], team: Sequence[str], robot: str) -> Assignment:
        ordered = ordered_team(nodes, team, robot)
        for group, (node, members) in enumerate(self.groups(nodes, ordered)):
            if robot in members:
                return Assignment(node, members,
                                  _params(self.params, node, group, ordered.index(robot)))
        raise ProtocolError(f"robot '{robot}' has no sub-team")   # groups cover the team


@dataclass(frozen=True)
class Vote:
    """The team goes on with candidate `offset` (modulo); params by `params` mode."""

    offset: int = 0
    params: str = "none"

    def __call__(self, nodes: Sequence[str], team: Sequence[str], robot: str) -> Choice:
        ordered = ordered_team(nodes, team, robot)
        node = nodes[self.offset % len(nodes)]
        return Choice(node, _params(self.params, node, 0, ordered.index(robot)))


@dataclass(frozen=True)
class Traitor:
    """`inner`, except that robot `robot` answers differently from what its teammates
    compute for it: for an allocation, alone when they take it along, or with the whole
    team when they leave it out; for a vote, another candidate than theirs."""

    inner: Union[Allocation, Vote]
    robot: str

    def __call__(self, nodes: Sequence[str], team: Sequence[str], robot: str
                 ) -> Union[Assignment, Choice]:
        ordered = ordered_team(nodes, team, robot)
        honest = self.inner(nodes, ordered, robot)
        if robot != self.robot or len(ordered) < 2:
            return honest
        if isinstance(honest, Choice):
            others = [n for n in nodes if n != honest.node]
            return Choice(others[0] if others else honest.node, honest.params)
        if len(honest.team) > 1:
            return Assignment(honest.node, (robot,), honest.params)
        return Assignment(honest.node, ordered, honest.params)


Strategy = Union[Allocation, Vote, Traitor]
