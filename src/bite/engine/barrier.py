"""The barriers of BITE (waitForTeam), one class per kind, and how one is counted.

A barrier is where the members of a sub-team meet before they decide: an Expansion
before ALLOCATE, a Vote before VOTE, and the two merges that heal a team that went
apart: a MergeExpansion (the team expands an entry again as one) and a RootMerge (it
chooses the root chain's node again). The kinds differ in whom they wait for: an
ordinary barrier leaves out for good a member failed while this robot was there (a
readmission does not bring it back into this decision, which teammates may have taken
without it already), while a merge counts everyone its READYs name, and waits one
failure timeout for a member it holds failed that a merge's starter named.

`count` is the decision's basis (C), a pure function of what the barrier collected:
every member computes it alike from the same READYs.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable, ClassVar, Dict, Optional, Sequence, Set, Tuple

from bite.engine.barrierbook import BarrierBook, Outcome
from bite.team.barriernames import EXPAND, NEXT, at_root
from bite.knowledge.facts import TRUE, Fact
from bite.team.messages import Entry, TeamMsg

Holds = Callable[[str], bool]


@dataclass
class Barrier:
    """waitForTeam: this robot waits at `ident` for every live member's READY."""

    merge: ClassVar[bool] = False
    ident: str
    kind: str                    # EXPAND or NEXT (bite.team.barriernames)
    subject: Entry               # the entry expanded, or the entry that terminated
    members: Tuple[str, ...]
    mine: TeamMsg
    options: Tuple[str, ...] = ()   # the nodes it chooses among (children or followers)
    counts: Dict[str, Tuple[str, ...]] = field(default_factory=dict)  # each READY's team
    excluded: Set[str] = field(default_factory=set)   # failed while this robot was here
    left_out_by: Set[str] = field(default_factory=set)   # READYs here without this robot
    readies: Dict[str, Tuple[Fact, ...]] = field(default_factory=dict)
    nodes: Dict[str, Tuple[str, ...]] = field(default_factory=dict)   # each READY's nodes
    last_sent: float = 0.0
    resends: int = 0             # retransmissions of `mine` since it last changed
    entered: float = 0.0
    outcome: Optional[Outcome] = None
    request: int = 0

    @property
    def at_root(self) -> bool:
        """A merge of the root: the parts share no entry."""
        return False

    def pause(self, gap: float) -> None:
        """Its robot was paused for `gap` seconds: its wait began that much later."""
        self.entered += gap

    def sent(self, now: float, again: bool) -> None:
        """This robot's READY went out at `now`: `again`, a retransmission of the same
        READY (the next waits longer); otherwise a READY that changed, whose
        retransmissions start over at the shortest wait."""
        self.last_sent = now
        self.resends = self.resends + 1 if again else 0

    def decided(self, outcome: Outcome) -> None:
        """The decision's basis, computed here or adopted from a COMMIT."""
        self.outcome = outcome

    def asked(self, request: int) -> None:
        """The method call the decision made is `request` (its answer is matched by it)."""
        self.request = request

    def widen(self, members: Tuple[str, ...]) -> None:
        """A merge that grew: it waits for `members`, and this robot's READY names them."""
        self.members = members
        self.mine = replace(self.mine, team=members)

    def drop(self, member: str) -> bool:
        """Whether `member` was one of the members; from now it is not."""
        if member not in self.members:
            return False
        self.members = tuple(m for m in self.members if m != member)
        return True

    def takes(self, sender: str) -> bool:
        """Whether a READY of member `sender` counts here (once undecided)."""
        return sender not in self.excluded

    def marks_left_out(self) -> bool:
        """Whether a READY that leaves this robot out means it decides without us."""
        return True

    def waits_for_failed(self, member: str) -> bool:
        """Whether this barrier still waits for `member`, held failed, for a while."""
        return False

    def fail(self, member: str) -> bool:
        """`member` was declared failed while this robot waits here: True when the
        READY changed (it no longer names `member`)."""
        if self.outcome is not None:
            return False
        self.excluded.add(member)
        self.left_out_by.discard(member)
        self.mine = replace(self.mine, team=tuple(m for m in self.mine.team if m != member))
        self.resends = 0     # the changed READY goes out at the next retry
        return True


class Expansion(Barrier):
    """Before ALLOCATE: the sub-team of `subject` chooses its children."""


class Vote(Barrier):
    """Before VOTE: the sub-team of the terminated `subject` chooses what follows."""


@dataclass
class MergeExpansion(Barrier):
    """The team expands `subject`'s entry again as one, after it went apart."""

    merge: ClassVar[bool] = True

    def takes(self, sender: str) -> bool:
        return True

    def marks_left_out(self) -> bool:
        return False

    def waits_for_failed(self, member: str) -> bool:
        # the teammate that started the merge has just readmitted it, and this robot
        # is about to: deciding without it would split the merge
        return any(member in t for t in self.counts.values())

    def fail(self, member: str) -> bool:
        return False


@dataclass
class RootMerge(MergeExpansion):
    """The parts share no entry: the team chooses the root chain's node again."""

    @property
    def at_root(self) -> bool:
        return True


def kind_of_barrier(kind: str, subject: Entry, merge: bool) -> type:
    if not merge:
        return Expansion if kind == EXPAND else Vote
    return RootMerge if at_root(subject.ident) else MergeExpansion


def ending_at_once(barrier: Barrier, decided: BarrierBook,
                   ends: Callable[[str, Holds], bool]
                   ) -> Callable[[Sequence[str], Holds], Tuple[str, ...]]:
    """What `count` leaves out of a vote after an entry that was chosen while its
    termination conditions already held (it ended as soon as it began, in the facts of
    the barrier that chose it, from the book of `decided` barriers): the followers that
    would end at once too. Without this, facts no behaviour gets to change (two parts
    merged, one in the attack, the other past it: Attack, EnemyDestroyed and the odd
    count all true) make the team vote round initialize -> attack -> initialize with no
    time in between, for ever, as the original would; with it, the chain stops after one
    such entry and goes on, or ends, from what the facts allow. Every member decides
    alike: both facts are those of completed barriers, the same on each."""
    subject = barrier.subject
    chosen_by = decided.outcome(subject.origin) if barrier.kind == NEXT else None
    if chosen_by is not None:
        chosen = {f.key: f.value for f in chosen_by.facts}
        if ends(subject.node, lambda key: chosen.get(key) == TRUE):
            return lambda candidates, holds: tuple(c for c in candidates if ends(c, holds))
    return lambda _candidates, _holds: ()


def count(barrier: Barrier, robot: str, qualifying: Callable[[Sequence[str], Holds],
                                                               Tuple[str, ...]],
          leave_out: Callable[[Sequence[str], Holds], Tuple[str, ...]],
          root_chain: Tuple[str, ...]) -> Outcome:
    """C computed from what the barrier collected, alike on every member.

    The condition facts of all counted READYs are merged by Lamport order (the latest
    version of each key wins, whatever FUSE policy the knowledge base uses), and the
    options whose preconditions hold in that merged view are the candidates, less
    those `leave_out` names (followers that would end at once after an entry that did).
    """
    merged: Dict[str, Fact] = {}
    # READYs name whom their senders wait for. One that leaves this robot out is
    # from a teammate deciding without it: not counted. A member another counted
    # READY leaves out is left out here too: that teammate decides without it, and
    # both must decide alike (the one left out merges later).
    counts = dict(barrier.counts, **{robot: barrier.mine.team})
    with_me = [m for m in barrier.members if m in barrier.readies and
               robot in counts.get(m, (robot,))]
    team = tuple(m for m in with_me if all(m in counts.get(r, (m,))
                                           for r in with_me if r != m))
    for member in team:
        for fact in barrier.readies[member]:
            held = merged.get(fact.key)
            if held is None or (fact.clock, fact.origin) > (held.clock, held.origin):
                merged[fact.key] = fact

    def holds(key: str) -> bool:
        return key in merged and merged[key].value == TRUE
    candidates = qualifying(barrier.options, holds)
    dropped = leave_out(candidates, holds)
    candidates = tuple(c for c in candidates if c not in dropped)
    if barrier.at_root:
        # the parts share no entry: each may go on with the root-chain node it ran
        # at the bottom of its stack (the root itself, run without testing its
        # preconditions, or a follower voted when they held), as its READY names
        going_on = {n for m in team for n in barrier.nodes.get(m, ())}
        candidates = tuple(n for n in root_chain if n in candidates or n in going_on)
    return Outcome(team, candidates, tuple(merged[k] for k in sorted(merged)))
