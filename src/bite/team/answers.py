"""What each robot answered at its decisions, as its heartbeats tell teammates.

ALLOCATE and VOTE answer for the robot whose service answers (docs/algorithm.md §3), so nothing
but the method's own care makes the members of a sub-team agree. Every robot therefore
announces, for its recent decisions, the entry it pushed: the barrier that decided it, the
entry's identity, its node and its sub-team (never its params: those are each robot's
own). A teammate that decided at the same barrier compares: when the two entries differ
and either one's sub-team names the other robot, their methods disagreed (one robot's
answer puts the other in a sub-team the other's own answer does not join). That is a bug
in the methods, not a failure of any robot, and is reported as such (bite.engine).

Only answers to the same question are compared: the same barrier, and the same team the
method was asked about (its currentTeam). Robots that decided with different members,
because one of them had declared a teammate failed, are the failure detector's business
(bite.engine's divergence rule), not a disagreement of the methods.

What a disagreement says (`described`): each robot keeps its own answer, and the entry
this robot pushed goes on without the teammate that did not join it (nor waits for it:
its barriers never come). The event names this robot's answer as it gave it (its entry
may have gone on without someone since), with its params.

One answer travels as `barrier@entry@node@member+member@asked+asked`: a plain string[]
field, readable in `rostopic echo` and in bags, like the heartbeat's stack.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

from bite.team import causes
from bite.team.barriernames import EXPAND, kind_of
from bite.team.messages import Entry


@dataclass(frozen=True)
class Answer:
    """The entry one robot pushed at one barrier."""

    barrier: str
    ident: str
    node: str
    team: Tuple[str, ...]
    asked: Tuple[str, ...]          # the currentTeam the method answered for

    def format(self) -> str:
        return (f"{self.barrier}@{self.ident}@{self.node}@{'+'.join(self.team)}"
                f"@{'+'.join(self.asked)}")

    def describe(self, robot: str) -> str:
        """`robot w1: pick [w1,w2]`, as the DISAGREEMENT event names each answer."""
        return f"robot {robot}: {self.node} [{','.join(self.team)}]"


def parse_answers(items: Sequence[str]) -> Optional[Tuple[Answer, ...]]:
    """The answers described by `items`, or None when any item is malformed.

    A heartbeat repeats its sender's answers until its next decision, and every robot
    reads it (the channel's filter, then the engine): the parse is cached."""
    return _parse(tuple(items))


@functools.lru_cache(maxsize=1024)
def _parse(items: Tuple[str, ...]) -> Optional[Tuple[Answer, ...]]:
    parsed = []
    for text in items:
        head = text.split("@", 2)
        if len(head) != 3 or ":" not in head[0] or not head[1]:
            return None
        tail = head[2].rsplit("@", 2)
        if len(tail) != 3 or not tail[0]:
            return None
        members, asked = (tuple(m for m in part.split("+") if m) for part in tail[1:])
        if not members or not asked:
            return None
        parsed.append(Answer(head[0], head[1], tail[0], members, asked))
    return tuple(parsed)


def disagree(mine: Answer, mine_robot: str, theirs: Answer, their_robot: str) -> bool:
    """Whether two robots' answers at one barrier contradict each other.

    Entries with the same identity agree (same parent decision, node and team). Different
    entries are fine when neither sub-team names the other robot (they were split apart);
    otherwise one of them was put in a sub-team it did not join."""
    if mine.barrier != theirs.barrier or mine.asked != theirs.asked or \
            mine.ident == theirs.ident:
        return False
    return their_robot in mine.team or mine_robot in theirs.team


def described(robot: str, mine: Answer, peer: str, theirs: Answer, params: str
              ) -> Tuple[Entry, str, str]:
    """The DISAGREEMENT event of `robot` about `peer`: its entry (this robot's answer),
    detail and cause."""
    kind = "allocation" if kind_of(mine.barrier) == EXPAND else "vote"
    rule = (f"'{robot}' goes on without '{peer}' in '{mine.node}'"
            if peer in mine.team else f"'{robot}' goes on in '{mine.node}'")
    entry = Entry(mine.ident, mine.node, mine.team, params, origin=mine.barrier)
    detail = (f"the {kind} answers at barrier '{mine.barrier}' disagree: "
              f"{mine.describe(robot)}; {theirs.describe(peer)}; each robot keeps its own "
              f"answer: {rule}")
    return entry, detail, causes.ALLOCATION if kind == "allocation" else causes.VOTE
