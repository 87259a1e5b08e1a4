"""The algorithm's steps (docs/algorithm.md §2) for one robot: the Transitions.

Push an entry and expand it, settle (start and stop behaviours, then monitor), pop what
terminated and vote, enter a barrier, decide from its count, take the method's answer,
halt; and the team-maintenance steps the Healer's intents call for (repair a level,
merge at an entry or at the root) and the declarations and readmissions the coordinator
hears of. It keeps no state of its own: it is the one place that moves the robot's
RobotState (bite.engine.state) from phase to phase; the parts of that state it drives
(PlanStack, Rendezvous, Healer, Peers) decide, it carries out, and nothing here calls an
entry point of the Engine.
"""
from __future__ import annotations

from typing import Optional, Sequence, Tuple

from bite.team import causes
from bite.team.answers import Answer, described
from bite.engine.barrierbook import NO_OUTCOME, Outcome
from bite.team.barriernames import (EXPAND, NEXT, ROOT, at_root, barrier_name, entry_ident,
                               merge_prefix, merge_subject, parse_merge, repair_subject)
from bite.engine.barrier import Barrier, count, ending_at_once, kind_of_barrier
from bite.engine.config import EXPANDING, HALTED, IDLE, JOINING, MONITORING, VOTING, EngineConfig
from bite.engine.healer import ExpandAgain, Intent, Repair, VoteRootAgain
from bite.engine.state import RobotState
from bite.team.messages import READY, CallAllocate, CallVote, Entry, Halt, Inform, TeamMsg
from bite.plan.model import Plan
from bite.team.eventkinds import DECISION, DISAGREEMENT, FAILURE, HALT, MERGE, READMIT


class Transitions:
    """The steps of one robot's BITE, carried out on its parts."""

    def __init__(self, state: RobotState, plan: Plan, config: EngineConfig) -> None:
        self.state, self.plan, self.config = state, plan, config
        # the parts of the state the steps drive, each changed only through its methods
        self.robot, self.team, self.facts, self.out = (state.robot, state.team, state.facts,
                                                       state.out)
        self.stack, self.peers, self.rendezvous = state.stack, state.peers, state.rendezvous
        self.healer, self.answers, self.beats = state.healer, state.answers, state.beats

    # ------------------------------------------------------------ the stack
    def start_root(self) -> None:
        root = Entry(entry_ident("root", self.plan.root, self.team), self.plan.root,
                     self.team)
        self.push(root)
        self.heartbeat()

    def push(self, entry: Entry) -> None:
        """PUSH then the expansion loop (lines 4-13) for the new top entry."""
        self.stack.push(entry)
        if self.check_termination():
            return
        children = self.stack.children(entry.node)
        if not children:
            self.settle()
            return
        self.state.enter(EXPANDING)
        self.enter_barrier(EXPAND, entry, children, entry.team)

    def settle(self) -> None:
        """Lines 14-18: stop what left the stack, start what is new, then monitor; then
        the repairs that failures during the decision left pending, in name order (as
        every teammate judges them, not in a set's order, which differs by process)."""
        self.stack.settle(self.state.now)
        self.rendezvous.close()
        self.state.enter(MONITORING)
        self.beats.announce(self.state.now)
        if self.check_termination():
            return
        while self.state.phase == MONITORING:
            member = self.peers.take_pending_repair()
            if member is None:
                break
            repair = self.healer.judge_repair(member)
            if repair is not None:
                self.start_repair(repair)

    def react(self) -> None:
        """A condition fact changed: it may end an entry (barriers re-check on READYs)."""
        if self.state.phase not in (HALTED, IDLE, JOINING):
            self.check_termination()

    def check_termination(self) -> bool:
        """Lines 26-33: pop down to the top-most terminated entry; True if one was."""
        index = self.stack.terminated(self.facts.holds)
        if index is None:
            return False
        done = self.stack.entries[index]
        self.stack.pop_from(index, f"'{done.node}' terminated")
        self.rendezvous.close()
        self.state.enter(VOTING)
        self.enter_barrier(NEXT, done, self.stack.followers(done.node), done.team)
        return True

    # ------------------------------------------------------------ barriers
    def enter_barrier(self, kind: str, subject: Entry, options: Sequence[str],
                      members: Tuple[str, ...], merge: bool = False,
                      going_on: Tuple[str, ...] = ()) -> None:
        """waitForTeam with INFORM: announce candidates and condition facts, then wait.
        The READY is a snapshot, fixed once made (retransmissions repeat it, so every
        member counts the same facts from this robot); it names the members this robot
        waits for, so one left out learns it (at a merge of the root, the nodes are the
        one this robot ran at the bottom)."""
        ident = barrier_name(kind, subject.ident)
        excluded = set() if merge else {m for m in members if self.peers.is_failed(m)}
        mine = TeamMsg(sender=self.robot, kind=READY, barrier=ident,
                       team=tuple(m for m in members if m not in excluded),
                       nodes=going_on if merge and at_root(subject.ident)
                       else self.stack.qualifying(options, self.facts.holds),
                       facts=tuple(self.facts.believed_facts(self.stack.condition_keys)))
        barrier = kind_of_barrier(kind, subject, merge)(
            ident, kind, subject, members, mine, tuple(options), entered=self.state.now,
            excluded=excluded)
        self.rendezvous.enter(barrier)
        if len(members) > 1:
            self.send_ready(barrier)
        commit = self.rendezvous.book.take_early_commit(ident)
        if commit is not None:
            self.decide(barrier, commit)
        else:
            self.try_complete(barrier)

    def send_ready(self, barrier: Barrier, again: bool = False) -> None:
        """Send this robot's READY at `barrier`; a READY that changed (`again` false)
        starts its retransmissions over at the shortest wait."""
        barrier.sent(self.state.now, again)
        self.out.send(barrier.mine, self.state.now)

    def try_complete(self, barrier: Barrier) -> None:
        if self.rendezvous.complete(barrier, self.state.now):
            self.decide(barrier, count(barrier, self.robot, self.stack.qualifying,
                                       ending_at_once(barrier, self.rendezvous.book,
                                                      self.stack.ends),
                                       self.stack.root_chain))

    def decide(self, barrier: Barrier, outcome: Outcome) -> None:
        """The barrier completed: call the method on C, or handle an empty C. Hold
        what the decision was computed from: a member that decided by COMMIT must not
        act on an older belief than its teammates (INFORM of the barrier)."""
        barrier.decided(outcome)
        self.rendezvous.book.complete(barrier.ident, outcome)
        new = self.facts.fuse_all(outcome.facts)
        if new:
            self.out.put(Inform(tuple(new)))
        if not outcome.candidates:
            self._no_candidates(barrier)
            return
        barrier.asked(self.state.next_request())
        subject = self.plan.node(barrier.subject.node)
        if barrier.kind == EXPAND:
            self.out.put(CallAllocate(barrier.request, subject.allocate_method,
                                      outcome.candidates, outcome.team))
            return
        method = subject.vote_method or next(
            (self.plan.node(n).vote_method for n in barrier.options
             if self.plan.node(n).vote_method), "")
        if method:
            self.out.put(CallVote(barrier.request, method, outcome.candidates, outcome.team))
        else:     # a merge at a root without followers: its one node is the answer
            self.voted(barrier, outcome.candidates[0], "")

    def _no_candidates(self, barrier: Barrier) -> None:
        """No child qualifies: the entry runs as a leaf. No follower: line 42 or Halt."""
        if barrier.kind == EXPAND:
            self.out.event(DECISION, barrier.subject, f"{barrier.ident}: no child's "
                           "preconditions hold; the entry runs without children",
                           causes.NO_CHILD, barrier.ident)
            self.settle()
            return
        self.out.event(DECISION, barrier.subject, f"{barrier.ident}: no follower's "
                       "preconditions hold", causes.NO_FOLLOWER, barrier.ident)
        if self.stack.entries:
            self.settle()
        else:
            self.halt(Halt(True, "plan finished", causes.PLAN_FINISHED))

    def allocated(self, barrier: Barrier, node: str, team: Tuple[str, ...],
                  params: str) -> None:
        """ALLOCATE's answer, checked: the child entry (lines 12-13)."""
        parent = barrier.subject
        self.decided(barrier, Entry(entry_ident(parent.ident, "/", node, team), node, team,
                                    params, barrier.ident))

    def voted(self, barrier: Barrier, node: str, params: str) -> None:
        """VOTE's answer, checked: the follower for the same team (line 40)."""
        team = (barrier.outcome or NO_OUTCOME).team
        done = barrier.subject
        self.decided(barrier, Entry(entry_ident(done.ident, ">", node, team), node, team,
                                    params, barrier.ident))

    def decided(self, barrier: Barrier, entry: Entry) -> None:
        """This robot's answer at `barrier` is `entry`: push it (goto 4), then compare
        the answer with those teammates already announced for the same barrier."""
        self.out.event(DECISION, entry, barrier.ident, barrier=barrier.ident)
        self.rendezvous.close()
        asked = barrier.outcome.team if barrier.outcome else entry.team
        mine = Answer(barrier.ident, entry.ident, entry.node, entry.team, asked)
        contradictions = self.answers.decided(mine)
        self.push(entry)
        for _mine, peer, theirs in contradictions:
            self.disagreement(mine, peer, theirs)

    def method_failed(self, message: str) -> None:
        """A method gave no usable answer: report it and halt this robot (non-zero)."""
        barrier = self.rendezvous.open
        self.out.event(FAILURE, self.stack.top(), message, causes.METHOD_FAILED,
                       barrier.ident if barrier is not None else "", team=self.team)
        self.halt(Halt(False, message, causes.METHOD_FAILED))

    def halt(self, halt: Halt) -> None:
        self.stack.stop_all("halt")
        self.rendezvous.close()
        self.state.enter(HALTED)
        self.beats.halted(halt.ok)
        self.out.event(HALT, None, halt.reason, halt.cause, team=self.team)
        self.heartbeat()
        self.out.put(halt)

    # ------------------------------------------------------- disagreements
    def disagreement(self, mine: Answer, peer: str, theirs: Answer) -> None:
        """Two answers at one barrier that contradict each other are a disagreement of
        the methods, never a failure (bite.team.answers): report it; the entry
        this robot pushed goes on without `peer`, who did not join it."""
        index = self.stack.index_of(mine.ident)
        params = self.stack.entries[index].params if index is not None else ""
        entry, detail, cause = described(self.robot, mine, peer, theirs, params)
        self.out.event(DISAGREEMENT, entry, detail, cause, mine.barrier, peer=peer)
        if peer in mine.team:
            self._leave_out(mine.ident, peer)

    def _leave_out(self, ident: str, member: str) -> None:
        """Entry `ident` goes on without `member`. Nothing that came of it can name
        `member`, so only the entry itself and a barrier it is the subject of shrink."""
        for index, entry in enumerate(self.stack.entries):
            if entry.ident == ident and member in entry.team:
                self.stack.set_team(index, tuple(m for m in entry.team if m != member))
        barrier = self.rendezvous.open
        if barrier is not None and barrier.subject.ident == ident and barrier.drop(member):
            self.try_complete(barrier)

    # ------------------------------------------------------------ heartbeats
    def heartbeat(self) -> None:
        self.beats.send(self.state.now, self.state.phase)

    # ------------------------------------------------------ team maintenance
    def declare_failed(self, member: str, detail: str, cause: str) -> None:
        """`member` is out of the team until it is heard again: report, repair, and
        tell the team at once by a heartbeat."""
        self.peers.declare(member)
        barrier = self.rendezvous.open
        if barrier is not None:
            barrier.fail(member)
        self.out.event(FAILURE, None, detail, cause,
                       barrier.ident if barrier is not None else "", team=(member,))
        self.beats.at_once(self.state.now)
        repair = self.healer.on_failure(member, self.state.phase == MONITORING)
        if repair is not None:
            self.start_repair(repair)

    def readmit(self, member: str, incarnation: int) -> None:
        """`member`, declared failed, is heard again and hears this robot: the
        declaration is withdrawn, and its stack is compared with ours at its heartbeat.
        Its later failures are judged afresh."""
        self.peers.readmit(member, self.state.now)
        self.healer.forget(member)
        self.out.event(READMIT, None,
                       f"robot '{member}' is heard again (incarnation {incarnation}) and "
                       "hears this robot: readmitted", causes.HEARD_AGAIN, team=(member,))
        self.beats.at_once(self.state.now)

    def carry_out(self, intent: Optional[Intent]) -> None:
        """What the Healer decided (None: nothing)."""
        if isinstance(intent, Repair):
            self.start_repair(intent)
        elif isinstance(intent, ExpandAgain):
            self.start_merge(intent)
        elif isinstance(intent, VoteRootAgain):
            self.start_root_merge(intent)

    def start_repair(self, repair: Repair) -> None:
        entry, member = self.stack.entries[repair.index], repair.member
        survivors = tuple(m for m in entry.team if not self.peers.is_failed(m) and m != member)
        if self.robot not in survivors:
            return
        self.healer.repaired(entry.ident, member)
        self.stack.cut_above(repair.index, f"re-allocating '{entry.node}' without '{member}'")
        self.stack.set_team(repair.index, survivors)
        self.state.enter(EXPANDING)
        subject = Entry(repair_subject(entry.ident, member), entry.node, survivors,
                        entry.params)
        self.enter_barrier(EXPAND, subject, self.stack.children(entry.node), survivors)

    def start_merge(self, merge: ExpandAgain) -> None:
        """Merge at `stack[index]`: stop what runs above it, and expand it again with
        the members both sides count (a member this robot has as failed stays in when
        the merge's starter names it), under a barrier every member names alike."""
        entry = self.stack.entries[merge.index]
        members = tuple(sorted(set(merge.others) |
                               {m for m in entry.team if not self.peers.is_failed(m)}))
        if self.robot not in members or self.widen_merge(
                merge_prefix(EXPAND, entry.ident), members, merge.generation):
            return
        self.healer.joined(entry.ident, merge.generation)
        self.stack.cut_above(merge.index, f"merging the team at '{entry.node}'")
        kept = self.stack.set_team(merge.index, members)
        subject = Entry(merge_subject(entry.ident, merge.generation), entry.node, members,
                        entry.params)
        barrier = barrier_name(EXPAND, subject.ident)
        self.out.event(MERGE, kept, f"{barrier}: the team expands '{entry.node}' again "
                       f"as one, with {list(members)}", causes.MERGE_ENTRY, barrier)
        self.state.enter(EXPANDING)
        self.enter_barrier(EXPAND, subject, self.stack.children(entry.node), members,
                           merge=True)

    def start_root_merge(self, merge: VoteRootAgain) -> None:
        """The two sides share no entry: stop everything, and vote together on the root
        chain's node to go on with, as after a terminated root entry."""
        peers = self.peers
        members = tuple(sorted(set(merge.others) | {
            m for m in self.team if not peers.is_failed(m) and not peers.is_halted(m)}))
        if self.widen_merge(merge_prefix(NEXT, ROOT), members, merge.generation):
            return
        self.healer.joined(ROOT, merge.generation)
        bottom = (self.stack.entries[0].node,) if self.stack.entries else ()
        self.stack.pop_from(0, "merging the team at the root")
        subject = Entry(merge_subject(ROOT, merge.generation), self.plan.root, members)
        barrier = barrier_name(NEXT, subject.ident)
        self.out.event(MERGE, None, f"{barrier}: the team chooses the root's node again "
                       f"as one, with {list(members)}", causes.MERGE_ROOT, barrier,
                       team=members, node=self.plan.root)
        self.state.enter(VOTING)
        self.enter_barrier(NEXT, subject, self.stack.root_chain, members, merge=True,
                           going_on=bottom)

    def widen_merge(self, prefix: str, members: Sequence[str], generation: int) -> bool:
        """Join the undecided merge this robot waits at instead of starting another
        (Rendezvous.widen); with more members, its READY and the entry grow too."""
        joined, wider = self.rendezvous.widen(prefix, members, generation)
        if wider:
            barrier = self.rendezvous.open
            assert barrier is not None
            self.send_ready(barrier)
            merge = parse_merge(barrier.ident)
            for index, entry in enumerate(self.stack.entries):
                if merge is not None and entry.ident == merge.entry:
                    self.stack.set_team(index, wider)
        return joined

    def finish_with(self, peer: str, gone: bool = False) -> None:
        """`peer` halted while this robot was apart from it (heard again halted, or
        `gone` quiet after its linger). Once half the team or more has, the team
        finished the plan while this robot was apart: it finishes too. Half is enough:
        two halves of a split that hear each other again after one finished cannot
        merge any more, and the other half would run the plan again alone. A peer that
        was at the barrier this robot waits at answers its READYs with the COMMIT that
        ended the plan: that one is waited for."""
        if self.state.phase == HALTED or not self.peers.half_halted():
            return
        barrier = self.rendezvous.undecided()
        if not gone and barrier is not None and peer in barrier.readies:
            return
        self.out.event(MERGE, None, f"robot '{peer}' and half the team or more finished "
                       "the plan while this robot was apart: so does it",
                       causes.FINISHED_APART, team=self.team)
        self.halt(Halt(True, "plan finished", causes.PLAN_FINISHED))
