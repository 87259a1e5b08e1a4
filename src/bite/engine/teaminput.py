"""What the team says, and what its silence means, for one robot: the TeamInput.

The coordinator hands it every message of the team channel and, at each tick, the
question who fell silent. It reads each message with the part that owns what it is about
(Peers: who is heard, restarted, halted, and their stacks; the Rendezvous: READYs and
COMMITs; the Healer: what a readmitted teammate's stack or a COMMIT that leaves this
robot out calls for) and has the Transitions carry out what follows. It keeps no state
of its own.
"""
from __future__ import annotations

from typing import Iterable, Tuple

from bite.team import causes
from bite.engine.barrierbook import Outcome
from bite.team.barriernames import merge_prefix, parse_merge
from bite.engine.barrier import Barrier
from bite.engine.config import HALTED, HALTED_NOT_OK
from bite.engine.teammate import APART, STOPPED, UNSETTLED
from bite.engine.rendezvous import LATE, NOT_A_MEMBER, OPEN
from bite.engine.state import RobotState
from bite.engine.transitions import Transitions
from bite.knowledge.facts import Fact
from bite.engine.liveness import DIVERGED
from bite.team.messages import COMMIT, ENGINE_KINDS, FACT, HEARTBEAT, READY, Inform, TeamMsg
from bite.team.eventkinds import READMIT


class TeamInput:
    """Team messages and silences, read for one robot."""

    def __init__(self, state: RobotState, steps: Transitions) -> None:
        self.state, self.steps = state, steps
        # the parts of the state it reads, each changed only through its methods
        self.robot, self.team, self.facts, self.out = (state.robot, state.team, state.facts,
                                                       state.out)
        self.stack, self.peers, self.rendezvous = state.stack, state.peers, state.rendezvous
        self.healer, self.answers, self.relay = state.healer, state.answers, state.relay

    def message(self, msg: TeamMsg) -> None:
        """A message from the team channel (any kind; the engine keeps its own)."""
        sender = msg.sender
        if sender == self.robot:
            return
        if sender not in self.team:
            self.out.dropped("foreign_sender")
            return
        if msg.kind == FACT:
            # knowledge, even from a robot declared failed: its knowledge base takes it too
            self._on_fact_message(msg)
        copy = self.relay.copy_of(msg, self.state.now)
        if copy is not None:
            self.out.send_on(copy)
        restarted = self.peers.heard(msg, self.state.now)
        if restarted:
            self.peers.started_again(sender)     # it takes part again
        if self.state.phase == HALTED:
            # finished: it only answers late READYs, also of a robot it had as failed
            if msg.kind in ENGINE_KINDS:
                self.out.received(msg.kind)
            if msg.kind == READY:
                self._answer_late_ready(msg)
            return
        if self.peers.is_failed(msg.sender):
            if not self._from_failed(msg, restarted):
                return
        elif restarted and msg.kind == HEARTBEAT:
            self.out.event(READMIT, None, f"robot '{msg.sender}' started again "
                           f"(incarnation {msg.incarnation}): it rejoins", causes.RESTARTED,
                           team=(msg.sender,))
            self.peers.rejoining(msg.sender)
        kind = msg.kind
        if kind == HEARTBEAT:
            self.out.received(kind)
            self._on_heartbeat(msg)
        elif kind == READY:
            self.out.received(kind)
            if self.relay.stale(msg):
                self.out.dropped("stale_ready")
            else:
                self._on_ready(msg)
        elif kind == COMMIT:
            self.out.received(kind)
            self._on_commit(msg)

    def _conditions(self, facts: Iterable[Fact]) -> Tuple[Fact, ...]:
        keys = self.stack.condition_keys
        return tuple(f for f in facts if f.key in keys)

    def _on_fact_message(self, msg: TeamMsg) -> None:
        """A teammate's knowledge base sent facts to this robot: take the condition facts
        here, as on_fact would. The local knowledge base reads the same message and
        keeps the facts, but does not hand teammates' facts back (bite.knowledge.base.ToEngine): one
        process hop and two messages less per fact, and a termination the fact causes
        is noticed that hop earlier."""
        if self.robot in msg.recipients and \
                self.facts.fuse_all(list(self._conditions(msg.facts))):
            self.steps.react()

    def _from_failed(self, msg: TeamMsg, restarted: bool) -> bool:
        """A message from a teammate held failed: True when it is readmitted by it and
        the message is read on. That it finished is so whether or not it hears this
        robot: counted (otherwise a robot holding the finished half failed never saw
        half the team halt, and ran on alone once they had gone quiet)."""
        peers = self.peers
        if restarted:
            peers.restarted_while_failed(msg.sender)
        if msg.kind == HEARTBEAT and msg.phase == HALTED and not peers.is_halted(msg.sender):
            peers.finished(msg.sender)
            self.steps.finish_with(msg.sender)
            if self.state.phase == HALTED:
                return False
        if msg.kind != HEARTBEAT or (msg.heard and self.robot not in msg.heard) or \
                msg.phase == HALTED_NOT_OK:
            self.out.dropped("from_failed")
            return False
        self.steps.readmit(msg.sender, msg.incarnation)
        barrier = self.rendezvous.undecided()
        merge = parse_merge(barrier.ident) if barrier is not None and barrier.merge \
            else None
        if merge is not None and msg.sender not in barrier.members:
            # a merge is where the team takes its members back: one readmitted while
            # this robot waits there takes part (otherwise copies of the others' READYs,
            # bite.engine.relay, complete it before the READY that names it comes)
            self.steps.widen_merge(merge_prefix(merge.kind, merge.entry), (msg.sender,),
                                   merge.generation)
        return True

    def _on_heartbeat(self, msg: TeamMsg) -> None:
        peers, sender = self.peers, msg.sender
        news = peers.heartbeat(msg, self.state.now)
        if news == STOPPED:
            self.steps.declare_failed(sender, f"robot '{sender}' halted with an error: "
                                      "the team goes on without it", causes.ROBOT_STOPPED)
            return
        if msg.answers:
            for mine, peer, theirs in self.answers.heard(sender, msg.answers):
                self.steps.disagreement(mine, peer, theirs)
            news = peers.after_heartbeat(sender)
        if news == APART:
            # it finished apart from this robot (heard again, or it left us out)
            peers.settled(sender)
            self.steps.finish_with(sender)
        elif news == UNSETTLED:
            settled, intent = self.healer.reconcile(sender, self.state.phase)
            self.steps.carry_out(intent)
            if settled:
                peers.settled(sender)

    def _on_ready(self, msg: TeamMsg) -> None:
        facts = self._conditions(msg.facts)
        new = self.facts.fuse_all(facts)
        if new:
            self.out.put(Inform(tuple(new)))
        place = self.rendezvous.place(msg, facts)
        barrier = self.rendezvous.open
        if place == LATE:
            self._answer_late_ready(msg)
        elif place == OPEN and barrier is not None:
            if barrier.merge and barrier.outcome is None and self.robot in msg.team:
                # a merge its starters named with more members: wait for them too
                self.steps.widen_merge(msg.barrier, msg.team, 0)
            if self.rendezvous.take(msg, facts) == NOT_A_MEMBER:
                self.out.dropped("not_a_member")   # its facts were informed above
        else:
            intent = self.healer.from_ready(msg.barrier) or \
                self.healer.join_merge(msg.barrier, msg.team, self.state.phase)
            if intent is not None:
                self.steps.carry_out(intent)
                return
        if new:
            self.steps.react()
        if self.rendezvous.open is not None:
            self.steps.try_complete(self.rendezvous.open)

    def _answer_late_ready(self, msg: TeamMsg) -> None:
        commit = self.rendezvous.late_answer(msg, self.state.now)
        if commit is not None:
            self.out.send(commit, self.state.now)

    def _on_commit(self, msg: TeamMsg) -> None:
        barrier = self.rendezvous.undecided()
        if msg.team and self.robot not in msg.team and barrier is not None and \
                barrier.ident == msg.barrier:
            self._decided_without_me(msg, barrier)
            return
        if not msg.team or self.robot not in msg.team:
            self.out.dropped("bad_commit")
            return
        self._adopt_commit(msg)

    def _adopt_commit(self, msg: TeamMsg) -> None:
        """A COMMIT whose team holds this robot: decide the open barrier it is for by
        it, or keep it for a barrier this robot has not come to yet."""
        outcome = Outcome(tuple(msg.team), tuple(msg.nodes), self._conditions(msg.facts))
        barrier = self.rendezvous.open
        if barrier is not None and barrier.ident == msg.barrier:
            if barrier.outcome is None:
                self.steps.decide(barrier, outcome)
        elif msg.barrier not in self.rendezvous.book:
            self.rendezvous.book.early_commit(msg.barrier, outcome)

    def _decided_without_me(self, msg: TeamMsg, barrier: Barrier) -> None:
        """A COMMIT for the barrier this robot waits at leaves it out."""
        peers, now = self.peers, self.state.now
        live = [m for m in barrier.members if m != self.robot and not peers.is_halted(m)
                and self.rendezvous.awaited(m, barrier, now)]
        if peers.is_halted(msg.sender) and not msg.nodes and \
                (not live or peers.half_halted()):
            # the team found nothing to go on with while this robot was out, and has
            # finished: so does this robot (it ends the plan, or runs the entry as a
            # leaf), as with finish_with
            self.steps.decide(barrier, Outcome(tuple(msg.team), (),
                                               self._conditions(msg.facts)))
        elif peers.is_halted(msg.sender):
            # it went on without this robot and has finished since: nothing to merge
            # with, nor wait for
            peers.departed(msg.sender)
            barrier.left_out_by.discard(msg.sender)
            # its answer is in: if half the team finished so, this robot finishes with
            # them (deciding here without them would run the rest of the plan again)
            self.steps.finish_with(msg.sender, gone=True)
            if self.state.phase != HALTED:
                self.steps.try_complete(barrier)
        else:
            self.steps.carry_out(self.healer.left_out(msg, now))

    def silences(self) -> None:
        """Teammates silent past their timeout are declared failed (one that had halted
        has departed: apart, if this robot is not done with it); members heard at
        another barrier for too long have diverged."""
        steps, peers = self.steps, self.peers
        for member, timeout in peers.newly_silent(self.state.now):
            if peers.is_halted(member):
                # done lingering, and this robot is still not done with it: apart
                peers.departed(member)
                steps.finish_with(member, gone=True)
                if self.state.phase == HALTED:
                    return
                continue
            steps.declare_failed(member, f"robot '{member}' silent for more than "
                                         f"{timeout:.3g} s: declared failed",
                                 causes.ROBOT_SILENT)
        barrier = self.rendezvous.undecided()
        if barrier is not None:
            waiting = self.rendezvous.waiting_for(self.state.now)
            for member, elsewhere, timeout in peers.diverged(
                    waiting, barrier.ident, barrier.entered, self.rendezvous.book,
                    self.state.now):
                if peers.is_joining(member) and not (barrier.merge and barrier.at_root):
                    # started again, it waits to be taken back and could not join this
                    # barrier (a vote at the root that is not a merge, or a merge at an
                    # entry whose stack no heartbeat showed it: entries not running
                    # yet are not in heartbeats): take it back at the root, where a
                    # restarted robot joins without a stack to take
                    steps.carry_out(self.healer.take_back_at_root(member))
                    return
                steps.declare_failed(
                    member, f"robot '{member}' is heard but has been at barrier "
                            f"'{elsewhere or 'none'}', not '{barrier.ident}', for "
                            f"more than {DIVERGED * timeout:g} s: declared failed",
                    causes.ROBOT_DIVERGED)
        if self.rendezvous.open is not None:
            steps.try_complete(self.rendezvous.open)
