"""Where this robot meets its sub-team: the Rendezvous owns the open barrier and the book.

It holds the one barrier this robot waits at (or none), the book of barriers completed,
and READYs and COMMITs that came ahead of this robot (bite.engine.barrierbook), and answers
with verdicts: whether a READY counts here, is late (answer it with this COMMIT), is
early, or is from a robot that is not a member; whether the barrier can be decided;
whom it still waits for; when this robot's READY goes out again. It never acts: the
coordinator sends, decides and moves on.
"""
from __future__ import annotations

from typing import Optional, Sequence, Tuple

from bite.engine.barrierbook import BarrierBook, first_answerers
from bite.engine.barrier import Barrier
from bite.engine.config import EngineConfig
from bite.engine.peers import Peers
from bite.team.barriernames import parse_merge
from bite.team.messages import COMMIT, TeamMsg

LATE = "late"              # a barrier decided already: answer with its COMMIT
OPEN = "open"              # for the open barrier
EARLY = "early"            # a barrier this robot has not come to yet: kept for it
COUNTED = "counted"        # at the open barrier (counted if it may be)
NOT_A_MEMBER = "not_a_member"   # at the open barrier, from a robot that is not a member


class Rendezvous:
    """The open barrier of one robot and the book of the others."""

    def __init__(self, robot: str, config: EngineConfig, peers: Peers) -> None:
        self.robot = robot
        self.config = config
        self.peers = peers
        self.book = BarrierBook(config.remember_barriers)
        self.open: Optional[Barrier] = None

    def close(self) -> None:
        """This robot left its open barrier: decided, popped past or halted."""
        self.open = None

    def pause(self, gap: float) -> None:
        """This robot was paused for `gap` seconds: the open barrier's wait started later."""
        if self.open is not None:
            self.open.pause(gap)

    def undecided(self) -> Optional[Barrier]:
        """The open barrier while it waits (not yet decided)."""
        barrier = self.open
        return barrier if barrier is not None and barrier.outcome is None else None

    def enter(self, barrier: Barrier) -> None:
        """`barrier` is open now, with what came ahead of this robot for it."""
        early = self.book.take_early(barrier.ident)
        if early is not None:
            barrier.readies.update(early.readies)
            barrier.counts.update(early.counts)
            barrier.nodes.update(early.nodes)
        barrier.readies[self.robot] = barrier.mine.facts
        barrier.nodes[self.robot] = barrier.mine.nodes
        self.open = barrier

    def place(self, msg: TeamMsg, facts: tuple) -> str:
        """Where `msg`, a READY with these condition `facts`, belongs: LATE, OPEN (the
        open barrier: `take` it there) or EARLY (kept in the book for when this robot
        comes there)."""
        if msg.barrier in self.book:
            return LATE
        barrier = self.open
        if barrier is not None and barrier.ident == msg.barrier:
            return OPEN
        self.book.early_ready(msg.barrier, msg.sender, facts, tuple(msg.nodes),
                              tuple(msg.team))
        return EARLY

    def take(self, msg: TeamMsg, facts: tuple) -> str:
        """A READY at the open barrier: COUNTED there if it may be, or NOT_A_MEMBER."""
        barrier = self.open
        assert barrier is not None and barrier.ident == msg.barrier
        if msg.sender not in barrier.members:
            return NOT_A_MEMBER
        if barrier.outcome is None and barrier.takes(msg.sender):
            barrier.readies.setdefault(msg.sender, facts)
            barrier.nodes.setdefault(msg.sender, tuple(msg.nodes))
            if self.robot not in msg.team and barrier.marks_left_out():
                barrier.left_out_by.add(msg.sender)
            barrier.counts[msg.sender] = tuple(msg.team)   # (merges widen)
        return COUNTED

    def late_answer(self, msg: TeamMsg, now: float) -> Optional[TeamMsg]:
        """The COMMIT that answers `msg`, a READY for a barrier decided here, if this
        robot is one to answer it now (bite.engine.barrierbook.first_answerers)."""
        outcome = self.book.outcome(msg.barrier)
        if outcome is None:
            return None
        retry = self.config.retry_period
        again = self.book.late_again(msg.barrier, msg.sender, now, retry)
        if not again and self.robot not in first_answerers(msg.sender, outcome.team):
            return None
        if not self.book.answer_due(msg.barrier, msg.sender, now, retry):
            return None
        return TeamMsg(sender=self.robot, kind=COMMIT, barrier=msg.barrier,
                       team=outcome.team, nodes=outcome.candidates, facts=outcome.facts)

    def awaited(self, member: str, barrier: Barrier, now: float) -> bool:
        """Whether `barrier` waits for `member`'s READY: not once it departed, nor once
        it failed, except at a merge whose READYs name it, for one failure timeout:
        if it failed indeed, the wait ends."""
        peers = self.peers
        if peers.is_departed(member) or (member in barrier.excluded and not barrier.merge):
            return False
        if not peers.is_failed(member):
            return True
        return barrier.waits_for_failed(member) and self._within_timeout(member, barrier, now)

    def complete(self, barrier: Barrier, now: float) -> bool:
        """Whether `barrier` can be decided here now: every awaited member's READY
        came, and no teammate decides it without this robot (its COMMIT tells how),
        and at a merge no READY awaits the readmission of this robot."""
        if barrier.outcome is not None or \
                any(not self.peers.is_failed(m) for m in barrier.left_out_by):
            return False
        return all((m in barrier.readies and not self.readmitting(m, barrier, now))
                   or not self.awaited(m, barrier, now) for m in barrier.members)

    def readmitting(self, member: str, barrier: Barrier, now: float) -> bool:
        """At a merge, `member`'s READY leaves this robot out though this robot holds
        it live: it still holds this robot failed, and readmits it as soon as it hears
        it, with a READY that names it. Deciding before that READY comes would count
        without `member` here while it counts with this robot there (the parts met
        at the merge decide differently). Waited for one failure timeout, as a member
        held failed is: if this robot is not heard there, the wait ends."""
        peers = self.peers
        return barrier.merge and self.robot not in barrier.counts.get(member, (self.robot,)) \
            and not peers.is_failed(member) and not peers.is_halted(member) \
            and self._within_timeout(member, barrier, now)

    def _within_timeout(self, member: str, barrier: Barrier, now: float) -> bool:
        """Less than `member`'s failure timeout since this robot came to `barrier`: how
        long a merge waits for a member held failed, or for one to readmit this robot."""
        return now - barrier.entered < self.peers.liveness.timeout_of(member, now)

    def waiting_for(self, now: float) -> Tuple[str, ...]:
        """Members whose READY the open barrier still lacks."""
        barrier = self.undecided()
        if barrier is None:
            return ()
        return tuple(m for m in barrier.members
                     if m not in barrier.readies and self.awaited(m, barrier, now))

    def resend_at(self, barrier: Barrier, merge_due: Optional[Tuple[float, str, tuple]]
                  ) -> float:
        """When this robot's READY at `barrier` is sent again: a retry period after the
        last send, twice as long after each unanswered retransmission, but never longer
        than a heartbeat period; never while the robot, left out of the barrier, waits
        to merge back from it (each READY there only draws COMMITs it has had).

        Retransmissions are for READYs lost on the way (a lossy link, a connection not
        yet made). A barrier that waits long waits for a slow or failing teammate,
        which more READYs do not hasten: at a fixed retry period every waiting member
        of a large team sends several READYs a second, every one read by every robot,
        on the cores the slow teammate needs to catch up (bench/PROFILE.md, scale 32).
        A heartbeat period bounds the extra wait a lost READY costs, as a lost
        heartbeat costs its news."""
        if merge_due is not None and merge_due[1] == barrier.ident:
            return merge_due[0]
        cap = max(self.config.retry_period, self.config.heartbeat_period)
        wait = min(self.config.retry_period * 2 ** min(barrier.resends, 32), cap)
        return barrier.last_sent + wait

    def widen(self, prefix: str, members: Sequence[str], generation: int
              ) -> Tuple[bool, Tuple[str, ...]]:
        """This robot already waits at an undecided merge of the same entry (`prefix`):
        the new members join that one instead of a newer merge that would stop it,
        unless the newer one's generation is higher. Generations only go up, so two
        parts that started merges of one entry apart (one counted a merge the other
        never saw) meet at the higher one. (joined it, the members it has now if they
        grew, else ())."""
        barrier = self.undecided()
        if barrier is None or not barrier.merge or not barrier.ident.startswith(prefix):
            return False, ()
        waiting = parse_merge(barrier.ident)
        if waiting is not None and waiting.generation < generation:
            return False, ()
        wider = tuple(sorted(set(barrier.members) | set(members)))
        if wider == barrier.members:
            return True, ()
        barrier.widen(wider)
        return True, wider
