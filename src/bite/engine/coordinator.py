"""One robot's BITE (docs/algorithm.md §2) as a state machine: events in, actions out.

This is the coordinator, Engine: its public methods are the inputs, and each routes what
happened to the part that owns it (docs/architecture.md has the map): the PlanStack (the
stack and the behaviours), Peers (what is known of each teammate), the Rendezvous (the
open barrier and the book), the Healer (repairs and merges, as intents), and the
Transitions (the algorithm's steps, carried out on those parts); the Outbox collects
what to do, in order. Those parts, the phase and the clock are one value, the robot's
RobotState (bite.engine.state): `Engine.state`, which a test builds, prints, compares
and digests.

The engine never sleeps and never does I/O. Its shell (the ROS node `BITE.py`, or
`bite.sim.simulation`) feeds it what happened (a team message, a condition fact from the knowledge
base, an allocate/vote answer, a behaviour's exit, the clock) and carries out what it
returns (send, start, stop, call a method, inform the knowledge base, publish an event,
halt). Every wait is "until this event": barriers complete when the last READY arrives,
monitoring reacts to the fact that makes a termination condition true.

How teammates stay in agreement:
- each barrier has an identity derived from the stack entry it decides for
  (`expand:<entry>` before ALLOCATE, `next:<entry>` before VOTE), and entry identities are
  derived from the decisions that created them, so a READY never counts for another barrier;
- a READY carries the sender's candidate nodes and its condition facts (the INFORM of lines
  8, 30 and 35); the decision is computed from the READYs the barrier collected (its basis),
  which every member collects alike, so members whose knowledge arrived in different orders
  still decide alike;
- a member that already decided answers a late READY with a COMMIT holding its basis, which
  the late member adopts: retransmission plus COMMIT make loss delay a decision, never block
  it, and a robot silent past the failure timeout is no longer waited for.
- params never enter an identity: ALLOCATE and VOTE answer for each robot alone, and only
  the node and team are the sub-team's. Heartbeats carry each robot's recent answers
  (bite.team.answers); answers to the same question that contradict each other are named
  (DISAGREEMENT), each robot keeps its own, and the entry goes on without the robot that
  did not join it, so a method's bug is never taken for a failure.

How the team stays live when robots disagree about who failed, and heals:
- a robot silent for its failure timeout is declared failed; barriers stop waiting for it
  and the level where it ran a child alone is re-allocated among the others (the timeout
  grows for a teammate whose long silences ended: a stalling link, bite.engine.liveness);
- a member that is heard but has been at another barrier, not one this robot decided, for
  two failure timeouts has diverged (it cannot hear us) and is declared failed likewise;
- a declaration is withdrawn (READMIT) once the robot is heard again and its heartbeat
  says it hears this robot, so a one-way link never makes anyone wait for a robot that
  cannot hear it; a robot declared failed never halts for it, it waits to be readmitted;
- readmitted, the two compare stacks and merge (MERGE): at the shallowest entry both run
  where one left the other out, everyone stops what runs above it and expands it again
  together under a barrier named after the entry and a generation; with no entry in
  common, they vote again on the root chain's node. A robot that arrives at a barrier its
  teammates decided without it (their COMMIT leaves it out) merges at that barrier's
  entry, later each time it keeps being left out there (bite.engine.mergebackoff: one teammate
  that cannot hear it leaves it out of every decision); a READY names whom its sender
  waits for, so members that count different teammates at one barrier still count the
  same READYs and decide alike;
- merge generations only go up: a robot waiting at a merge of an entry that hears a
  READY for a higher generation of it moves there, so two parts that counted merges
  apart meet; at a merge of the root each READY names the root-chain node its sender
  ran at the bottom, which the team may go on with;
- after an entry chosen while its termination already held (it ended at once), a vote
  leaves out followers that would end at once too, so facts no behaviour gets to change
  (two timelines merged) never make the team vote round a cycle for ever.
"""
from __future__ import annotations

from typing import Dict, FrozenSet, Iterable, List, Optional, Sequence, Tuple

from bite.engine.barrierbook import NO_OUTCOME
from bite.team.barriernames import EXPAND, NEXT
from bite.behaviors.crashnote import CrashNote
from bite.engine.barrier import Barrier
from bite.engine.config import HALTED, JOINING, EngineConfig, answer_problem
from bite.engine.state import RobotState
from bite.engine.teaminput import TeamInput
from bite.engine.transitions import Transitions
from bite.engine.view import StatusView
from bite.knowledge.facts import Fact, FusePolicy
from bite.team.messages import Counters, Entry, Halt, TeamMsg
from bite.plan.model import Plan


class Engine:
    """BITE for one robot. Public methods take one input each and return the actions
    to carry out, in order; no entry point calls another."""

    def __init__(self, robot: str, plan: Plan, team: Iterable[str],
                 config: EngineConfig = EngineConfig(),
                 policy: Optional[FusePolicy] = None, incarnation: int = 1) -> None:
        self.state = RobotState.initial(robot, team, plan, config, policy, incarnation)
        self.robot, self.team, self.incarnation = robot, self.state.team, incarnation
        self.plan, self.config = plan, config
        # the parts of the state the inputs reach, each changed only through its methods
        self.facts, self.out, self.plan_stack = (self.state.facts, self.state.out,
                                                 self.state.stack)
        self.peers, self.rendezvous = self.state.peers, self.state.rendezvous
        self.healer = self.state.healer
        self.steps = Transitions(self.state, plan, config)
        self.inbox = TeamInput(self.state, self.steps)

    # ----------------------------------------------------------------- inputs
    def start(self, now: float, rejoin: bool = False) -> List[object]:
        """Lines 0-4: the whole team runs the root; expand it.

        With `rejoin` (this robot's node was restarted while the team runs) it first
        listens: teammates that hear its new incarnation merge with it at the deepest
        entry they ran with it, and it takes the stack below that entry from their
        heartbeats. Heard by nobody within the startup grace, it starts at the root."""
        self.state.at(now)
        self.peers.liveness.expect_all(now, self.config.startup_grace)
        if rejoin:
            self.state.join_until(now + self.config.startup_grace)
            self.steps.heartbeat()
        else:
            self.steps.start_root()
        return self.out.take()

    def on_message(self, msg: TeamMsg, now: float) -> List[object]:
        """A message from the team channel (any kind; the engine keeps its own)."""
        self._advance(now)
        self.inbox.message(msg)
        return self.out.take()

    def on_fact(self, fact: Fact, now: float) -> List[object]:
        """A fact version from the local knowledge base (conditions matter here)."""
        self._advance(now)
        if fact.key in self.plan_stack.condition_keys and self.facts.fuse(fact):
            self.steps.react()
        return self.out.take()

    def on_allocate_answer(self, request: int, node: str, team: Sequence[str],
                           params: str, now: float) -> List[object]:
        """ALLOCATE's answer for this robot (lines 12-13)."""
        self._advance(now)
        barrier = self._asked(request, EXPAND)
        if barrier is None:
            return self.out.take()
        outcome = barrier.outcome or NO_OUTCOME
        asked, candidates = outcome.team, outcome.candidates
        new_team = tuple(sorted(set(team)))
        problem = answer_problem(self.robot, node, candidates, asked, new_team)
        if problem:
            self.steps.method_failed(
                f"allocation service '{self.plan.node(barrier.subject.node).allocate_method}'"
                f" of robot '{self.robot}', asked nodes {list(candidates)} currentTeam "
                f"{list(asked)}, answered node '{node}' newTeam {list(new_team)} params "
                f"'{params}': {problem}; it must answer for the robot it serves: one of the "
                "nodes, and a newTeam from currentTeam with that robot in it")
        else:
            self.steps.allocated(barrier, node, new_team, params)
        return self.out.take()

    def on_vote_answer(self, request: int, node: str, params: str,
                       now: float) -> List[object]:
        """VOTE's answer (line 40): the next node for the same team; goto 4."""
        self._advance(now)
        barrier = self._asked(request, NEXT)
        if barrier is None:
            return self.out.take()
        outcome = barrier.outcome or NO_OUTCOME
        problem = answer_problem(self.robot, node, outcome.candidates)
        if problem:
            self.steps.method_failed(
                f"vote service '{self.plan.node(barrier.subject.node).vote_method}' of "
                f"robot '{self.robot}', asked nodes {list(outcome.candidates)} currentTeam "
                f"{list(outcome.team)}, answered node '{node}' params '{params}': "
                f"{problem}; it must answer one of the nodes")
        else:
            self.steps.voted(barrier, node, params)
        return self.out.take()

    def on_method_error(self, request: int, message: str, now: float) -> List[object]:
        """The allocate/vote service could not be called or failed."""
        self._advance(now)
        barrier = self.rendezvous.open
        if barrier is not None and barrier.request == request:
            self.steps.method_failed(message)
        return self.out.take()

    def on_behavior_exit(self, entry_id: str, code: int, now: float,
                         crash: Optional[CrashNote] = None) -> List[object]:
        """A behaviour process ended by itself: restart it per policy, or report it; the
        exception it crashed with, when it left one (`crash`), goes into the FAILURE."""
        self._advance(now)
        halt = self.plan_stack.exited(entry_id, code, crash, self.config)
        if halt is not None and self.state.phase != HALTED:
            self.steps.halt(halt)
        return self.out.take()

    def on_abandon(self, reason: str, cause: str, now: float) -> List[object]:
        """The shell cannot go on (the ROS master is gone for good: causes.MASTER_LOST):
        halt, not ok, stopping every running entry."""
        self._advance(now)
        if self.state.phase != HALTED:
            self.steps.halt(Halt(False, reason, cause))
        return self.out.take()

    def on_tick(self, now: float) -> List[object]:
        """Time passed: heartbeats, retransmissions, failure detection."""
        self._advance(now)
        steps, state = self.steps, self.state
        if now >= state.beats.next:
            steps.heartbeat()
        if state.phase == HALTED:
            return self.out.take()
        if state.phase == JOINING and now >= state.join_by:
            steps.start_root()             # nobody took it back: the team is new
        self.inbox.silences()
        steps.carry_out(self.healer.merge_back_due(now))
        barrier = self.rendezvous.undecided()
        if barrier is not None and \
                now >= self.rendezvous.resend_at(barrier, self.healer.merge_due):
            steps.send_ready(barrier, again=True)
        return self.out.take()

    # ------------------------------------------------- views for shells and tests
    @property
    def phase(self) -> str:
        return self.state.phase

    @property
    def stack(self) -> List[Entry]:
        return self.plan_stack.entries

    @property
    def running(self) -> Dict[str, Entry]:
        return self.plan_stack.running

    @property
    def barrier(self) -> Optional[Barrier]:
        return self.rendezvous.open

    @property
    def failed(self) -> FrozenSet[str]:
        """The teammates this robot holds failed (a copy)."""
        return self.peers.failed

    @property
    def declared_me(self) -> FrozenSet[str]:
        """The teammates whose heartbeats leave this robot out (a copy)."""
        return self.peers.declared_me

    @property
    def readmitted(self) -> int:
        return self.peers.readmitted

    @property
    def counters(self) -> Counters:
        return self.out.counters

    def view(self) -> StatusView:
        """The robot's status now, one snapshot (bite.engine.view)."""
        barrier = self.rendezvous.open
        return StatusView(self.state.phase, tuple(self.plan_stack.entries),
                          tuple(sorted(self.plan_stack.running)),
                          barrier.ident if barrier else "", self.waiting_for(),
                          tuple(sorted(self.peers.failed)))

    def snapshot(self) -> tuple:
        """This robot's whole state as plain data (RobotState.snapshot)."""
        return self.state.snapshot()

    def digest(self) -> str:
        """A stable name of that state: equal states, equal digests."""
        return self.state.digest()

    def deciding(self) -> bool:
        """Whether a barrier is open (the team decides; a shell puts other work off)."""
        return self.rendezvous.open is not None

    def peers_done(self) -> bool:
        """Every teammate has halted: nobody can still need our COMMITs or heartbeats.
        One declared failed is not done: it may be a robot restarting (roslaunch's
        respawn), which must hear that the team finished rather than start the plan
        alone; the node lingers for it, no longer than its LINGER."""
        return self.peers.all_halted()

    def waiting_for(self) -> Tuple[str, ...]:
        """Members whose READY the current barrier still lacks."""
        return self.rendezvous.waiting_for(self.state.now)

    def next_deadline(self) -> float:
        """When on_tick next has something to do (heartbeats go on while halted)."""
        deadline = self.state.beats.next
        if self.state.phase == HALTED:
            return deadline
        barrier = self.rendezvous.undecided()
        due = self.healer.merge_due
        if barrier is not None:
            deadline = min(deadline, self.rendezvous.resend_at(barrier, due))
        if due is not None:
            deadline = min(deadline, due[0])
        return min(deadline, self.peers.next_silence(self.state.now, deadline))

    # ------------------------------------------------------------- routing
    def _advance(self, now: float) -> None:
        """The clock moves to `now`. The shell calls in at least every heartbeat period
        (next_deadline), so a gap of half a failure timeout means this robot itself did
        not run (stopped, swapped out, starved): the teammates' silence in it is its own
        doing, and their failure and divergence clocks move on by the gap. Otherwise it
        would declare the whole team failed as it resumes, before it reads what they sent
        meanwhile."""
        gap = now - self.state.now
        if gap > self.config.failure_timeout / 2:
            self.peers.liveness.shift(gap)
            self.rendezvous.pause(gap)
        self.state.at(now)

    def _asked(self, request: int, kind: str) -> Optional[Barrier]:
        """The open barrier whose method call `request` is, if it is of `kind`."""
        barrier = self.rendezvous.open
        if barrier is None or barrier.request != request or barrier.kind != kind:
            return None
        return barrier

