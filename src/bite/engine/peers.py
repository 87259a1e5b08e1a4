"""What one robot knows of each teammate: the Peers tracker.

Like raft's progress tracker, one part holds every teammate's state, so no other part
keeps a set of its own about them: when it was heard and where (bite.engine.liveness), which
start of its node it runs (its incarnation), whether it is declared failed, halted,
departed (halted, then quiet: not a failure), whether its heartbeats leave this robot out,
whether it must be settled with after a readmission or a restart, the repairs its failure
still owes, and its last stack (parsed once per heartbeat that changed it). What these
mean for the stack (a repair, a merge, finishing apart) is the coordinator's and the
Healer's; Peers answers questions about the team and changes its records when told.
"""
from __future__ import annotations

from typing import Container, Dict, Iterator, List, Sequence, Set, Tuple

from bite.engine.config import HALTED, HALTED_NOT_OK
from bite.engine.liveness import Liveness
from bite.team.messages import ENGINE_KINDS, KNOWLEDGE_KINDS, TeamMsg
from bite.team.stackinfo import StackItem, parse_stack


class Peers:
    """The teammates of `robot`, one record each (kept as the sets and maps below)."""

    def __init__(self, robot: str, team: Tuple[str, ...], failure_timeout: float,
                 heartbeat_period: float = 0.2) -> None:
        self.robot = robot
        self.team = team
        self.liveness = Liveness(robot, team, failure_timeout, heartbeat_period)
        self.failed: Set[str] = set()
        self.departed: Set[str] = set()       # halted, then went quiet: not a failure
        self.halted: Set[str] = set()
        self.stopped: Set[str] = set()        # halted with an error: gone, not finished
        self.declared_me: Set[str] = set()    # their heartbeats leave this robot out
        self.unsettled: Set[str] = set()      # readmitted: compare stacks at its heartbeat
        self.restarted: Set[str] = set()      # heard with a new incarnation
        self.pending_repairs: Set[str] = set()   # failed while this robot decided
        self.readmitted = 0                   # declarations withdrawn (robots heard again)
        self._readmitted_at: Dict[str, float] = {}
        self._incarnations: Dict[str, int] = {}
        self._stacks: Dict[str, Tuple[str, ...]] = {}
        self._hears: Dict[str, Tuple[str, ...]] = {}   # by member: whom it hears (empty: all)
        self._parsed: Dict[str, Tuple[Tuple[str, ...], List[StackItem]]] = {}

    def heard(self, msg: TeamMsg, now: float) -> bool:
        """A teammate's message arrived; True when it says its node started again.

        Only the main node's own messages say that it runs: a robot's knowledge base
        sends whatever its main node does (a DIGEST every second while anything it sent
        is unacknowledged, and no ACK reaches it once the main node that relays them
        died), and a team that counted it waited for ever for a robot whose BITE.py had
        died (or, at the start of 32 robots, declared failed one whose BITE.py was still
        starting, heard first through its knowledge base)."""
        kind, sender = msg.kind, msg.sender
        if kind in ENGINE_KINDS and msg.via:
            # a copy sent on (bite.engine.relay): the sender speaks, but this robot
            # does not hear it itself, and its heartbeat must go on saying so
            self.liveness.vouched(msg.via, (sender,), now)
        elif kind in ENGINE_KINDS:
            self.liveness.heard(sender, now)
        known = self._incarnations.get(sender, 0)
        # (0: a sender that does not say. Knowledge messages carry their knowledge
        # base's incarnation, not the main node's, and say nothing of this one's start.)
        starts = 0 if kind in KNOWLEDGE_KINDS else msg.incarnation
        if starts <= known:
            return False
        self._incarnations[sender] = starts
        if known == 0:
            return False
        self.liveness.restarted(sender)
        return True

    def heartbeat(self, msg: TeamMsg, now: float) -> None:
        """A teammate's heartbeat: its stack, where it is, whether it halted."""
        self._stacks[msg.sender] = tuple(msg.stack)
        self._hears[msg.sender] = tuple(msg.heard)
        self.liveness.at_barrier(msg.sender, msg.barrier, now)
        self.liveness.vouched(msg.sender, tuple(msg.heard), now)
        if msg.phase == HALTED:
            # still waited for at barriers: it answers late READYs with COMMIT
            self.halted.add(msg.sender)
        elif msg.phase == HALTED_NOT_OK:
            self.stopped.add(msg.sender)
        if not msg.team or self.robot in msg.team:
            self.declared_me.discard(msg.sender)
        else:
            self.declared_me.add(msg.sender)

    def missed(self, sender: str) -> bool:
        """Whether a teammate's last heartbeat says it does not hear `sender` but hears
        this robot (which can send `sender`'s messages on to it: bite.engine.relay)."""
        for member, hears in self._hears.items():
            if hears and member != sender and self.robot in hears and sender not in hears \
                    and member not in self.halted:
                return True
        return False

    def stack_of(self, member: str) -> List[StackItem]:
        """`member`'s running entries as its last heartbeat told them ([] if none)."""
        raw = self._stacks.get(member, ())
        cached = self._parsed.get(member)
        if cached is None or cached[0] != raw:
            cached = (raw, parse_stack(raw) or [])
            self._parsed[member] = cached
        return cached[1]

    def stacks(self) -> List[List[StackItem]]:
        """Every teammate's last stack, in the order they were first heard."""
        return [self.stack_of(member) for member in self._stacks]

    def declare(self, member: str) -> None:
        self.failed.add(member)

    def started_again(self, member: str) -> None:
        """`member` was heard in a new incarnation: a stop it sent before no longer holds."""
        self.stopped.discard(member)

    def rejoining(self, member: str) -> None:
        """`member`, not held failed, started again: it rejoins and is not settled yet."""
        self.unsettled.add(member)
        self.restarted.add(member)

    def repair_later(self, member: str) -> None:
        """`member`'s repair waits until this robot monitors again."""
        self.pending_repairs.add(member)

    def merged_back(self, member: str) -> None:
        """A merge takes in `member`, which had started again."""
        self.restarted.discard(member)

    def readmit(self, member: str, now: float) -> None:
        """`member`, declared failed, is heard again and hears this robot."""
        self.failed.discard(member)
        self.departed.discard(member)
        self.pending_repairs.discard(member)
        self.readmitted += 1
        self._readmitted_at[member] = now
        self.unsettled.add(member)

    def newly_silent(self, now: float) -> Iterator[Tuple[str, float]]:
        """Teammates still counted that have been silent past their failure timeout,
        in team order, each with its timeout, each judged as it is asked for (what is
        done about one comes before the next is judged)."""
        for member in self.team:
            if member == self.robot or member in self.failed or member in self.departed:
                continue
            timeout = self.liveness.timeout_of(member, now)
            if self.liveness.lost(member, now):
                yield member, timeout

    def diverged(self, waiting: Sequence[str], barrier: str, entered: float,
                 decided: Container[str], now: float) -> Iterator[Tuple[str, str, float]]:
        """Of the members `barrier` still waits for (`waiting`), those that will never
        come: (member, the barrier it is at, "" for none; its timeout). It will not if
        it has been elsewhere all along for DIVERGED failure timeouts, at a barrier that
        is not this one and not one this robot `decided` (behind, it waits for its
        method or a COMMIT; ahead, it answers our READYs with a COMMIT within a few
        retries). Judged afresh from its readmission: a teammate readmitted while still
        elsewhere is otherwise declared failed again at once, over and over (at 32
        robots on two cores, a thousand times in two minutes). Each is judged as it is
        asked for: declaring one may decide a barrier, which changes what `decided`
        holds for the next."""
        for member in waiting:
            if member in self.halted:
                continue
            since = max(entered, self._readmitted_at.get(member, entered))
            elsewhere = self.liveness.elsewhere(member, barrier, since, decided, now)
            if elsewhere is not None:
                yield member, elsewhere, self.liveness.timeout_of(member, now)

    def next_silence(self, now: float, default: float) -> float:
        """When the first teammate still counted will have been silent too long."""
        lost_at = self.liveness.lost_at
        return min((lost_at(m, now) for m in self.team if m != self.robot and
                    m not in self.failed and m not in self.departed), default=default)

    def half_halted(self) -> bool:
        """Half the team or more (this robot, running, is in the team) has finished the
        plan. A teammate that halted with an error did not finish it: it counts as a
        robot that stopped (declared failed), not toward this half, so that one robot's
        crash never makes the rest end the plan early."""
        return 2 * len(self.halted) >= len(self.team)

    def all_halted(self) -> bool:
        """Every teammate halted, ok or not: nobody is left to answer."""
        return all(m == self.robot or m in self.halted or m in self.stopped
                   for m in self.team)
