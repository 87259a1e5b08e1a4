"""Every answer the Allocate/Vote contract allows (docs/algorithm.md §3), for methods
the explorer does not run: a user's own (a ROS service it cannot call), or any method
under `bite_explore --methods any`. A vote answers one of the nodes it was given; an
allocation answers, for the robot that asks, one of the nodes and a sub-team of the team
it was given that holds that robot. Each robot answers for itself, so robots may answer
one allocation inconsistently: the engine must cope (its disagreement rule), and the
explorer checks that it does.
"""
from __future__ import annotations

import itertools
from typing import List, Union

from bite.protocols import Assignment, Choice
from bite.team.messages import CallAllocate, CallVote

Answer = Union[Assignment, Choice]


def allowed(call: Union[CallAllocate, CallVote], robot: str) -> List[Answer]:
    """The answers `robot`'s method may give to `call`, in a fixed order (the first is
    what the fair continuation takes)."""
    if isinstance(call, CallVote):
        return [Choice(node) for node in call.nodes]
    others = [m for m in call.team if m != robot]
    teams = [tuple(sorted((robot,) + extra)) for size in range(len(others), -1, -1)
             for extra in itertools.combinations(others, size)]
    return [Assignment(node, team) for node in call.nodes for team in teams]
