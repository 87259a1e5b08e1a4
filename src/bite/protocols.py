"""The standard allocation and vote methods (docs/algorithm.md §3) as pure functions.

The service nodes (`Allocate.py`, `Vote.py`) and the simulation both call these, so a
decision taken in a unit test is the decision taken on ROS. Every function sorts the team
first, so teammates that list the team in different orders still agree. Candidate nodes
keep the order they are given in: the engine passes them in plan.xml order, and the
methods' meaning is positional ("the first robot gets nodes[0]").
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Dict, Sequence, Tuple


@dataclass(frozen=True)
class Assignment:
    """One robot's share of an allocation: its node, its sub-team and its parameters."""

    node: str
    team: Tuple[str, ...]
    params: str = ""


@dataclass(frozen=True)
class Choice:
    """The outcome of a vote: the next node for the whole team, with parameters."""

    node: str
    params: str = ""


class ProtocolError(ValueError):
    """A method was asked something it cannot answer (no candidates, robot not in team)."""


def ordered_team(nodes: Sequence[str], team: Sequence[str], robot: str) -> Tuple[str, ...]:
    """The sorted team, once the request is one a method can answer for `robot`."""
    if not nodes:
        raise ProtocolError("no candidate nodes to allocate")
    ordered = tuple(sorted(set(team)))
    if robot not in ordered:
        raise ProtocolError(f"robot '{robot}' is not in the team {list(ordered)}")
    return ordered


def allocate_all(nodes: Sequence[str], team: Sequence[str], robot: str) -> Assignment:
    """The whole team runs the first candidate together."""
    ordered = ordered_team(nodes, team, robot)
    return Assignment(nodes[0], ordered)


def allocate_separate(nodes: Sequence[str], team: Sequence[str], robot: str) -> Assignment:
    """The first robot (by name) runs nodes[0] alone; the others run nodes[1] together."""
    ordered = ordered_team(nodes, team, robot)
    if robot == ordered[0]:
        return Assignment(nodes[0], ordered[:1])
    rest = ordered[1:]
    return Assignment(nodes[1] if len(nodes) > 1 else nodes[0], rest)


def allocate_half(nodes: Sequence[str], team: Sequence[str], robot: str) -> Assignment:
    """Everyone runs nodes[0]: the first half (at least one robot) 'left', the rest 'right'."""
    ordered = ordered_team(nodes, team, robot)
    half = max(1, len(ordered) // 2)
    left, right = ordered[:half], ordered[half:]
    if robot in left:
        return Assignment(nodes[0], left, "left")
    return Assignment(nodes[0], right, "right")


def vote(nodes: Sequence[str], team: Sequence[str], robot: str) -> Choice:
    """The team goes on with the first candidate."""
    ordered_team(nodes, team, robot)
    return Choice(nodes[0])


ALLOCATE_METHODS: Dict[str, Callable[[Sequence[str], Sequence[str], str], Assignment]] = {
    "allocate_all": allocate_all,
    "allocate_separate": allocate_separate,
    "allocate_half": allocate_half,
}
VOTE_METHODS: Dict[str, Callable[[Sequence[str], Sequence[str], str], Choice]] = {
    "vote": vote,
}


def split_params(params: str) -> Tuple[str, ...]:
    """The srv's params string as the behaviour's list: comma-separated, blanks dropped."""
    return tuple(p.strip() for p in params.split(",") if p.strip())
