"""How a team that lost a robot, or went apart, becomes one again: the Healer.

It decides repairs and merges and returns them as intents, which the coordinator carries
out (bite.engine.coordinator): Repair (re-allocate the level where a failed member ran a
child alone, without it), ExpandAgain (stop what runs above an entry and expand it again with
everyone), VoteRootAgain (the parts share no entry: choose the root chain's node again). It
owns what that takes: the merge generation each entry has reached (generations only go
up, so two parts that counted merges apart meet at the higher), the repairs made, and
when to merge back after being left out again and again (bite.engine.mergebackoff).

- A failure is repaired where the failed member ran a child alone; a repair READY that
  came first pulls this robot into the repair whatever it would have judged.
- A readmitted teammate's stack is compared with ours (`reconcile`): merge at the
  shallowest entry both run where one left the other out; a restarted one is taken back
  at the deepest entry it ran with us.
- A COMMIT that leaves this robot out (`left_out`) merges at the barrier's entry, at once
  the first time, later each time it keeps happening.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Optional, Sequence, Set, Tuple, Union

from bite.engine.answerbook import AnswerBook
from bite.team.barriernames import EXPAND, ROOT, barrier_name, parse_merge, repair_subject
from bite.engine.config import HALTED, IDLE, JOINING, EngineConfig
from bite.engine.peers import Peers
from bite.engine.planstack import PlanStack
from bite.engine.rendezvous import Rendezvous
from bite.engine.mergebackoff import MergeBackoff
from bite.team.messages import TeamMsg


@dataclass(frozen=True)
class Repair:
    """Re-allocate `stack[index]`'s children without the failed `member`."""

    index: int
    member: str


@dataclass(frozen=True)
class ExpandAgain:
    """Expand `stack[index]` again, generation `generation`, with `others` too."""

    index: int
    generation: int
    others: Tuple[str, ...]


@dataclass(frozen=True)
class VoteRootAgain:
    """Choose the root chain's node again, generation `generation`, with `others`."""

    generation: int
    others: Tuple[str, ...]


Intent = Union[Repair, ExpandAgain, VoteRootAgain]


class Healer:
    """Repairs and merges of one robot, decided as intents."""

    def __init__(self, robot: str, config: EngineConfig, stack: PlanStack, peers: Peers,
                 rendezvous: Rendezvous, answers: AnswerBook) -> None:
        self.robot = robot
        self.stack, self.peers = stack, peers
        self.rendezvous, self.answers = rendezvous, answers
        self._merges: Dict[str, int] = {}     # entry -> the latest merge generation joined
        self._repaired: Set[Tuple[str, str]] = set()
        self._backoff = MergeBackoff(config.retry_period, 2 * config.failure_timeout)
        # a merge back put off: (when, the barrier left out of, the team that decided)
        self.merge_due: Optional[Tuple[float, str, Tuple[str, ...]]] = None

    # ----------------------------------------------------------- generations
    def next_generation(self, entry: str) -> int:
        """The generation a new merge of `entry` (ROOT: of the root) starts."""
        return self._merges.get(entry, 0) + 1

    def joined(self, entry: str, generation: int) -> None:
        self._merges[entry] = generation

    # ----------------------------------------------------------- repairs
    def repaired(self, entry: str, member: str) -> None:
        self._repaired.add((entry, member))

    def forget(self, member: str) -> None:
        """`member` is back: its later failures are repaired afresh."""
        self._repaired = {(e, m) for e, m in self._repaired if m != member}

    def on_failure(self, member: str, monitoring: bool) -> Optional[Repair]:
        """`member` failed. A repair READY already received for this failure pulls
        this robot in whatever it judged; otherwise it judges from the member's last
        heartbeat, once monitoring (until then the repair is pending)."""
        for index, entry in enumerate(self.stack.entries):
            if member in entry.team and self.rendezvous.book.has_early(
                    barrier_name(EXPAND, repair_subject(entry.ident, member))):
                return Repair(index, member)
        if not monitoring:
            self.peers.repair_later(member)
            return None
        return self.judge_repair(member)

    def judge_repair(self, member: str) -> Optional[Repair]:
        """The level where the failed `member` ran a child alone, if this robot has one."""
        items = self.peers.stack_of(member)
        idents = [item.ident for item in items]
        entries = self.stack.entries
        for index, entry in enumerate(entries):
            if member not in entry.team or not self.stack.children(entry.node) or \
                    (entry.ident, member) in self._repaired:
                continue
            mine = entries[index + 1] if index + 1 < len(entries) else None
            if mine is not None and member in mine.team:
                continue            # we share the child: its other members go on
            if entry.ident in idents and idents.index(entry.ident) + 1 < len(items):
                child = items[idents.index(entry.ident) + 1]
                if child.team != (member,):
                    continue        # its sub-team still has members
            return Repair(index, member)
        return None

    def from_ready(self, barrier: str) -> Optional[Repair]:
        """A READY for a repair barrier this robot has not entered: join if it can tell
        which."""
        for index, entry in enumerate(self.stack.entries):
            for member in entry.team:
                if self.peers.is_failed(member) and barrier_name(EXPAND, repair_subject(
                        entry.ident, member)) == barrier \
                        and (entry.ident, member) not in self._repaired:
                    return Repair(index, member)
        return None

    # ----------------------------------------------------------- merges
    def reconcile(self, member: str, phase: str) -> Tuple[bool, Optional[Intent]]:
        """A readmitted `member` told its stack: (settled, what to do). Merge at the
        shallowest entry both run where one of the two left the other out (the level
        repaired without it, or where a split went apart). Where nothing left anyone
        out, the two are in step already, or one is behind and is merged when a COMMIT
        leaves it out. Not settled when it cannot tell yet (either stack is empty)."""
        if phase in (HALTED, IDLE, JOINING):
            return phase != JOINING, None
        if self.peers.is_restarted(member):
            intent = self.take_back(member)
            return intent is not None, intent
        known = self.peers.liveness.barrier_of(member)
        if known is not None:
            joined = self.join_merge(known, (), phase)
            if joined is not None:
                return True, joined
        items = self.peers.stack_of(member)
        if not self.stack.entries:
            return False, None             # judged once this robot runs something
        if not items:
            open_barrier = self.rendezvous.open
            if known is None or known == "" or known in self.rendezvous.book or \
                    (open_barrier is not None and open_barrier.ident == known):
                return False, None
            # it decides at a barrier this robot never came to, with nothing below it
            return True, VoteRootAgain(self.next_generation(ROOT), ())
        return True, self._split_level(member, {item.ident: item for item in items},
                                       items[0].team)

    def _split_level(self, member: str, theirs: dict, bottom: Tuple[str, ...]
                     ) -> Optional[Intent]:
        """Where this robot's stack and `member`'s (`theirs`, by entry) went apart."""
        entries = self.stack.entries
        for index, entry in enumerate(entries):
            item = theirs.get(entry.ident)
            if item is None:
                # not even the bottom: merge at the root
                return VoteRootAgain(self.next_generation(ROOT), bottom) if index == 0 else None
            if set(entry.team) != set(item.team) and \
                    (member not in entry.team or self.robot not in item.team):
                return ExpandAgain(index, self.next_generation(entry.ident), item.team)
            above = entries[index + 1] if index + 1 < len(entries) else None
            answer = self.answers.mine(above.origin) if above is not None else None
            if answer is not None and above.ident not in theirs and \
                    member in entry.team and member not in answer.asked:
                # the level's last decision was taken without it
                return ExpandAgain(index, self.next_generation(entry.ident), item.team)
        return None

    def take_back(self, member: str) -> Optional[ExpandAgain]:
        """`member` started again and remembers nothing: merge with it at the deepest
        entry it ran with us (the bottom one if it was left out of all)."""
        entries = self.stack.entries
        if not entries:
            return None
        self.peers.merged_back(member)
        index = max((i for i, e in enumerate(entries) if member in e.team), default=0)
        return ExpandAgain(index, self.next_generation(entries[index].ident), (member,))

    def take_back_at_root(self, member: str) -> VoteRootAgain:
        """`member` started again and could not join the barrier this robot waits at
        (a vote at the root that is not a merge, or a merge at an entry it has no stack
        to take for): vote at the root again with it, as a merge of the root, which a
        restarted robot joins without a stack to take."""
        self.peers.merged_back(member)
        return VoteRootAgain(self.next_generation(ROOT), (member,))

    def join_merge(self, barrier: str, team: Sequence[str], phase: str
                   ) -> Optional[Intent]:
        """`barrier` is a merge of an entry on this robot's stack, newer than any it
        joined: join it, with the members its READY names. Restarted (JOINING), this
        robot first takes the stack up to that entry from a teammate's heartbeat."""
        merge = parse_merge(barrier)
        if merge is None:
            return None
        named_elsewhere = bool(team) and self.robot not in team
        if merge.entry == ROOT:
            if merge.generation < self.next_generation(ROOT) or named_elsewhere:
                return None
            return VoteRootAgain(merge.generation, tuple(team))
        if phase == JOINING:
            self._adopt_stack(merge.entry)
        index = self.stack.index_of(merge.entry)
        if index is None or merge.generation < self.next_generation(merge.entry) or \
                named_elsewhere:
            return None
        return ExpandAgain(index, merge.generation, tuple(team))

    def _adopt_stack(self, ident: str) -> None:
        for items in self.peers.stacks():
            idents = [item.ident for item in items]
            if ident in idents:
                self.stack.adopt(items[:idents.index(ident) + 1])
                return

    def left_out(self, msg: TeamMsg, now: float) -> Optional[Intent]:
        """The barrier this robot waits at was decided without it (its teammates took
        it for failed meanwhile): merge at the entry the barrier is about, at once the
        first time, later if it keeps happening (bite.engine.mergebackoff)."""
        if self.merge_due is not None and self.merge_due[1] == msg.barrier:
            return None     # already due to merge back from this barrier
        top = self.stack.top()
        wait = self._backoff.delay(top.ident if top is not None else ROOT, now)
        if wait > 0:
            self.merge_due = (now + wait, msg.barrier, tuple(msg.team))
            return None
        return self._merge_back(tuple(msg.team))

    def merge_back_due(self, now: float) -> Optional[Intent]:
        """A merge back put off by left_out, if the robot still waits at the barrier it
        was left out of (otherwise the team took it back meanwhile)."""
        due = self.merge_due
        if due is None or now < due[0]:
            return None
        self.merge_due = None
        barrier = self.rendezvous.undecided()
        if barrier is not None and barrier.ident == due[1]:
            return self._merge_back(due[2])
        return None

    def _merge_back(self, team: Tuple[str, ...]) -> Intent:
        top = self.stack.top()
        if top is None:
            return VoteRootAgain(self.next_generation(ROOT), team)
        return ExpandAgain(len(self.stack.entries) - 1, self.next_generation(top.ident), team)
