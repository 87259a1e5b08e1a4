"""What one robot knows of each teammate: the Peers tracker.

Like raft's progress tracker, one part holds every teammate's state, so no other part
keeps a record of its own about them: when it was heard and where (bite.engine.liveness),
its standing (bite.engine.teammate: which start of its node it runs, whether it is
declared failed, halted, departed, whether its heartbeats leave this robot out, whether
it must be settled with after a readmission or a restart, the repair its failure still
owes), and its last stack (parsed once per heartbeat that changed it). Other parts ask
with the predicates and views below (views are copies) and change a standing only
through the methods named for what happened. What these
mean for the stack (a repair, a merge, finishing apart) is the coordinator's and the
Healer's; Peers answers questions about the team and changes its records when told.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Container, Dict, FrozenSet, Iterator, List, Optional, Sequence, Tuple

from bite.engine.liveness import Liveness
from bite.engine.teammate import DEPARTED, RUNNING, Teammate
from bite.team.messages import ENGINE_KINDS, KNOWLEDGE_KINDS, TeamMsg
from bite.team.stackinfo import StackItem, parse_stack


# what a teammate's heartbeat calls for (Peers.after_heartbeat)


class Peers:
    """The teammates of `robot`, one Teammate record each."""

    # caches of what the other fields determine (bite.engine.snapshot leaves them out)
    DERIVED = ("_counted", "_failed", "_parsed")

    def __init__(self, robot: str, team: Tuple[str, ...], failure_timeout: float,
                 heartbeat_period: float = 0.2) -> None:
        self.robot = robot
        self.team = team
        self.liveness = Liveness(robot, team, failure_timeout, heartbeat_period)
        self._mates: Dict[str, Teammate] = {m: Teammate(m) for m in team if m != robot}
        # the teammates still counted (not declared failed, not departed), in team order:
        # asked for at every turn of a shell's loop (next_silence), so kept until one of
        # the three changes that alter it (declare, readmit, departed)
        self._counted: Optional[Tuple[str, ...]] = None
        # the names of those declared failed, read for nearly every message: made again
        # from the records whenever a declaration changes (_changed)
        self._failed: FrozenSet[str] = frozenset()
        self.readmitted = 0                   # declarations withdrawn (robots heard again)
        self._stacks: Dict[str, Tuple[str, ...]] = {}
        self._hears: Dict[str, Tuple[str, ...]] = {}   # by member: whom it hears (empty: all)
        self._parsed: Dict[str, Tuple[Tuple[str, ...], List[StackItem]]] = {}

    # ------------------------------------------------------------------ views
    def standing(self, member: str) -> Teammate:
        """A copy of `member`'s record: what a test or a digest reads of it. The records
        themselves change only through this class's transitions below."""
        return replace(self._mates[member])

    @property
    def failed(self) -> FrozenSet[str]:
        """The teammates this robot holds failed (an immutable value)."""
        return self._failed

    @property
    def declared_me(self) -> FrozenSet[str]:
        """The teammates whose heartbeats leave this robot out (a copy)."""
        return frozenset(m for m, t in self._mates.items() if t.declares_me)

    def is_failed(self, member: str) -> bool:
        return member in self._failed

    def is_halted(self, member: str) -> bool:
        """It finished the plan (halted ok, or departed since)."""
        mate = self._mates.get(member)
        return mate is not None and mate.finish is not RUNNING

    def is_departed(self, member: str) -> bool:
        mate = self._mates.get(member)
        return mate is not None and mate.finish is DEPARTED

    def is_stopped(self, member: str) -> bool:
        mate = self._mates.get(member)
        return mate is not None and mate.stopped

    def is_unsettled(self, member: str) -> bool:
        mate = self._mates.get(member)
        return mate is not None and mate.unsettled

    def is_joining(self, member: str) -> bool:
        """Its last heartbeat says it started again and waits to be taken back."""
        mate = self._mates.get(member)
        return mate is not None and mate.joining

    def is_restarted(self, member: str) -> bool:
        mate = self._mates.get(member)
        return mate is not None and mate.restarted

    def declares_me(self, member: str) -> bool:
        mate = self._mates.get(member)
        return mate is not None and mate.declares_me

    # ------------------------------------------------------------ what happened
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
        mate = self._mates[sender]
        known = mate.incarnation
        # (0: a sender that does not say. Knowledge messages carry their knowledge
        # base's incarnation, not the main node's, and say nothing of this one's start.)
        starts = 0 if kind in KNOWLEDGE_KINDS else msg.incarnation
        if starts <= known:
            return False
        mate.starts(starts)
        if known == 0:
            return False
        self.liveness.restarted(sender)
        return True

    def heartbeat(self, msg: TeamMsg, now: float) -> str:
        """A teammate's heartbeat: its stack, where it is, whether it halted; what it
        calls for (after_heartbeat)."""
        self._stacks[msg.sender] = tuple(msg.stack)
        self._hears[msg.sender] = tuple(msg.heard)
        self.liveness.at_barrier(msg.sender, msg.barrier, now)
        self.liveness.vouched(msg.sender, tuple(msg.heard), now)
        mate = self._mates[msg.sender]
        mate.told(msg.phase, bool(msg.team) and self.robot not in msg.team)
        return mate.calls_for()

    def after_heartbeat(self, member: str) -> str:
        """What `member`'s heartbeat just read calls for (Teammate.calls_for)."""
        return self._mates[member].calls_for()

    def missed(self, sender: str) -> bool:
        """Whether a teammate's last heartbeat says it does not hear `sender` but hears
        this robot (which can send `sender`'s messages on to it: bite.engine.relay)."""
        for member, hears in self._hears.items():
            if hears and member != sender and self.robot in hears and sender not in hears \
                    and self._mates[member].finish is RUNNING:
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
        self._mates[member].declare()
        self._changed()

    def started_again(self, member: str) -> None:
        """`member` was heard in a new incarnation: a stop it sent before no longer holds."""
        self._mates[member].started_again()

    def rejoining(self, member: str) -> None:
        """`member`, not held failed, started again: it rejoins and is not settled yet."""
        self._mates[member].rejoining()

    def restarted_while_failed(self, member: str) -> None:
        """`member`, held failed, was heard in a new incarnation: remembered now, as the
        heartbeat that readmits it may be a later one."""
        self._mates[member].restarted_while_declared()

    def finished(self, member: str) -> None:
        """`member`'s heartbeat says it halted (also while this robot holds it failed)."""
        self._mates[member].finished()

    def departed(self, member: str) -> None:
        """`member` halted and then went quiet, or went on without this robot and has
        finished since: apart, not failed."""
        self._mates[member].departed()
        self._changed()

    def settled(self, member: str) -> None:
        """The stacks of `member` and this robot were compared after its readmission."""
        self._mates[member].settled()

    def repair_later(self, member: str) -> None:
        """`member`'s repair waits until this robot monitors again."""
        self._mates[member].repair_later()

    def take_pending_repair(self) -> Optional[str]:
        """The first teammate (by name) whose repair waited, no longer waiting; None."""
        pending = [m for m, t in self._mates.items() if t.repair_pending]
        if not pending:
            return None
        member = min(pending)
        self._mates[member].repair_taken()
        return member

    def merged_back(self, member: str) -> None:
        """A merge takes in `member`, which had started again."""
        self._mates[member].merged_back()

    def readmit(self, member: str, now: float) -> None:
        """`member`, declared failed, is heard again and hears this robot."""
        self._mates[member].readmit(now)
        self.readmitted += 1
        self._changed()

    def newly_silent(self, now: float) -> Iterator[Tuple[str, float]]:
        """Teammates still counted that have been silent past their failure timeout,
        in team order, each with its timeout, each judged as it is asked for (what is
        done about one comes before the next is judged)."""
        for member in self._still_counted():
            mate = self._mates[member]
            if mate.declared or mate.finish is DEPARTED:
                continue        # (what was done about an earlier one changed it)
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
            mate = self._mates[member]
            if mate.finish is not RUNNING:
                continue
            since = entered if mate.readmitted_at is None else max(entered, mate.readmitted_at)
            elsewhere = self.liveness.elsewhere(member, barrier, since, decided, now)
            if elsewhere is not None:
                yield member, elsewhere, self.liveness.timeout_of(member, now)

    def next_silence(self, now: float, default: float) -> float:
        """When the first teammate still counted will have been silent too long."""
        lost_at = self.liveness.lost_at
        return min((lost_at(m, now) for m in self._still_counted()), default=default)

    def _changed(self) -> None:
        """A declaration or a departure changed: the caches follow the records."""
        self._failed = frozenset(m for m, mate in self._mates.items() if mate.declared)
        self._counted = None

    def _still_counted(self) -> Tuple[str, ...]:
        if self._counted is None:
            self._counted = tuple(m for m, mate in self._mates.items()
                                  if not mate.declared and mate.finish is not DEPARTED)
        return self._counted

    def half_halted(self) -> bool:
        """Half the team or more (this robot, running, is in the team) has finished the
        plan. A teammate that halted with an error did not finish it: it counts as a
        robot that stopped (declared failed), not toward this half, so that one robot's
        crash never makes the rest end the plan early."""
        return 2 * sum(1 for mate in self._mates.values() if mate.finish is not RUNNING) >= \
            len(self.team)

    def all_halted(self) -> bool:
        """Every teammate halted, ok or not: nobody is left to answer."""
        return all(mate.finish is not RUNNING or mate.stopped for mate in self._mates.values())
