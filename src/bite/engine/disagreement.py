"""What a disagreement of the methods says, and who goes on with whom.

Two answers at one barrier that contradict each other (bite.engine.answerbook names each once)
are a disagreement of the allocation or vote methods, never a failure: each robot keeps
its own answer, and the entry this robot pushed goes on without the teammate that did
not join it (nor waits for it: its barriers never come). The event names this robot's
answer as it gave it (its entry may have gone on without someone since), with its params.
"""
from __future__ import annotations

from typing import Tuple

from bite.team import causes
from bite.team.answers import Answer
from bite.team.barriernames import EXPAND, kind_of
from bite.team.messages import Entry


def described(robot: str, mine: Answer, peer: str, theirs: Answer, params: str
              ) -> Tuple[Entry, str, str]:
    """The DISAGREEMENT's entry (this robot's answer), detail and cause."""
    kind = "allocation" if kind_of(mine.barrier) == EXPAND else "vote"
    rule = (f"'{robot}' goes on without '{peer}' in '{mine.node}'"
            if peer in mine.team else f"'{robot}' goes on in '{mine.node}'")
    entry = Entry(mine.ident, mine.node, mine.team, params, origin=mine.barrier)
    detail = (f"the {kind} answers at barrier '{mine.barrier}' disagree: "
              f"{mine.describe(robot)}; {theirs.describe(peer)}; each robot keeps its own "
              f"answer: {rule}")
    return entry, detail, causes.ALLOCATION if kind == "allocation" else causes.VOTE
