"""One robot's BITE (docs/algorithm.md §2) as a state machine: events in, actions out.

The engine never sleeps and never does I/O. Its shell (the ROS node `BITE.py`, or
`bite.sim`) feeds it what happened (a team message, a condition fact from the knowledge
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
  (bite.answers); answers to the same question that contradict each other are named
  (DISAGREEMENT), each robot keeps its own, and the entry goes on without the robot that
  did not join it, so a method's bug is never taken for a failure.

How the team stays live when robots disagree about who failed, and heals:
- a robot silent for its failure timeout is declared failed; barriers stop waiting for it
  and the level where it ran a child alone is re-allocated among the others (the timeout
  grows for a teammate whose long silences ended: a stalling link, bite.liveness);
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
  entry, later each time it keeps being left out there (bite.mergebackoff: one teammate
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

from dataclasses import dataclass, field, replace
from typing import Callable, Dict, Iterable, List, Optional, Sequence, Set, Tuple

from bite import causes
from bite.answerbook import AnswerBook
from bite.answers import Answer
from bite.barrierbook import NO_OUTCOME, BarrierBook, Outcome, first_answerers
from bite.crashnote import CrashNote
from bite.barriernames import (EXPAND, NEXT, ROOT, at_root, barrier_name, entry_ident,
                               kind_of, merge_prefix, merge_subject, parse_merge,
                               repair_subject)
from bite.knowledge import TRUE, Fact, FusePolicy, KnowledgeStore
from bite.liveness import DIVERGED, Liveness
from bite.mergebackoff import MergeBackoff
from bite.messages import (COMMIT, ENGINE_KINDS, FACT, HEARTBEAT, KNOWLEDGE_KINDS, READY,
                           CallAllocate, CallVote, Counters, EngineEvent, Entry, Halt,
                           Inform, Send, StartEntry, StopEntry, TeamMsg)
from bite.plan import Plan
from bite.stackinfo import StackItem, parse_stack

EXPANDING = "EXPANDING"
VOTING = "VOTING"
MONITORING = "MONITORING"
HALTED = "HALTED"
IDLE = "IDLE"
JOINING = "JOINING"   # restarted: waiting for the team to take it back (Engine.start)


# What a robot does when one of its behaviours crashed once more than max_restarts allows:
# "halt" (not ok, the exception as its reason: the robot cannot do its part, and the team
# goes on without it as without a robot that stopped), or "wait" (the entry stays on the
# stack: its termination conditions, which a parent's behaviour or a teammate may still
# bring about, end it). README, "When a behaviour fails", argues the default.
GAVE_UP_POLICIES = ("halt", "wait")


@dataclass(frozen=True)
class EngineConfig:
    """Timing and policy knobs; seconds on whatever clock the shell feeds in. These are
    the engine's defaults (bite.sim's); the ROS nodes change two of them, in one place
    (bite.ros.settings.ROS_ENGINE). A config that cannot work raises ValueError."""

    heartbeat_period: float = 0.2
    retry_period: float = 0.2
    failure_timeout: float = 2.0
    max_restarts: int = 2
    on_gave_up: str = "halt"         # a behaviour that gave up: halt the robot, or wait
    remember_barriers: int = 512
    startup_grace: float = 10.0      # a teammate never heard from is failed only after this
    stack_announce_delay: float = 0.1  # from settling to the heartbeat with the new stack

    def __post_init__(self) -> None:
        problems = config_problems(self)
        if problems:
            raise ValueError("; ".join(problems))


def config_problems(config: EngineConfig) -> List[str]:
    """What makes `config` unworkable, each naming the setting and what to do."""
    problems = [f"{name} must be more than 0 s (it is {getattr(config, name)})"
                for name in ("heartbeat_period", "retry_period", "failure_timeout")
                if not getattr(config, name) > 0]
    problems += [f"{name} must not be negative (it is {getattr(config, name)})"
                 for name in ("startup_grace", "stack_announce_delay", "max_restarts")
                 if getattr(config, name) < 0]
    if config.on_gave_up not in GAVE_UP_POLICIES:
        problems.append(f"on_gave_up must be one of {', '.join(GAVE_UP_POLICIES)} (it is "
                        f"'{config.on_gave_up}')")
    if config.remember_barriers < 1:
        problems.append(f"remember_barriers must be at least 1 (it is "
                        f"{config.remember_barriers})")
    if not problems and config.heartbeat_period >= config.failure_timeout / 2:
        # the engine is called at least once a heartbeat period, and a gap of half the
        # failure timeout means that this robot itself did not run (see Engine._advance)
        problems.append(f"heartbeat_period ({config.heartbeat_period} s) must be less than "
                        f"half of failure_timeout ({config.failure_timeout} s): otherwise "
                        "every quiet moment looks like this robot was paused, and "
                        "teammates would not hear it often enough to keep it")
    return problems




def answer_problem(robot: str, node: str, candidates: Sequence[str],
                   asked: Sequence[str] = (), new_team: Optional[Sequence[str]] = None
                   ) -> str:
    """What is wrong with a method's answer for `robot` ("" when nothing is): the node
    must be a candidate, and an allocation's newTeam must hold `robot` and come from the
    team it was asked about."""
    if not node:
        return "the node is empty, though there were candidates"
    if node not in candidates:
        return f"'{node}' is not one of the candidate nodes"
    if new_team is None:
        return ""
    if robot not in new_team:
        return f"newTeam leaves out '{robot}', the robot whose service answered"
    outside = [m for m in new_team if m not in asked]
    if outside:
        return f"newTeam names {outside}, who are not in currentTeam"
    return ""


def _root_chain(plan: Plan) -> Tuple[str, ...]:
    """The nodes the bottom of the stack can hold: the root and, in order, whatever its
    sequential edges lead to. A merge at the root chooses among them."""
    chain = [plan.root]
    for node in chain:
        chain += [f for f in plan.followers.get(node, ()) if f not in chain]
    return tuple(chain)


@dataclass
class _Barrier:
    """waitForTeam: this robot waits at `ident` for every live member's READY."""

    ident: str
    kind: str                    # EXPAND or NEXT (bite.barriernames)
    subject: Entry               # the entry expanded, or the entry that terminated
    members: Tuple[str, ...]
    mine: TeamMsg
    options: Tuple[str, ...] = ()   # the nodes it chooses among (children or followers)
    counts: Dict[str, Tuple[str, ...]] = field(default_factory=dict)  # each READY's team
    merge: bool = False
    # members failed at some time while this robot was here: a readmission does not
    # bring them back into this decision (teammates may have decided it without them
    # already); the next decision of the level, a merge, does
    excluded: Set[str] = field(default_factory=set)
    left_out_by: Set[str] = field(default_factory=set)   # READYs here without this robot
    readies: Dict[str, Tuple[Fact, ...]] = field(default_factory=dict)
    nodes: Dict[str, Tuple[str, ...]] = field(default_factory=dict)   # each READY's nodes
    last_sent: float = 0.0
    resends: int = 0             # retransmissions of `mine` since it last changed
    entered: float = 0.0
    outcome: Optional[Outcome] = None
    request: int = 0


class Engine:
    """BITE for one robot. Public methods return the actions to carry out, in order."""

    def __init__(self, robot: str, plan: Plan, team: Iterable[str],
                 config: EngineConfig = EngineConfig(),
                 policy: Optional[FusePolicy] = None, incarnation: int = 1) -> None:
        self.robot = robot
        self.incarnation = incarnation
        self.plan = plan
        self.team: Tuple[str, ...] = tuple(sorted(set(team)))
        if robot not in self.team:
            raise ValueError(f"robot '{robot}' is not in the team {list(self.team)}")
        self.config = config
        self.facts = KnowledgeStore(policy)
        self.condition_keys = plan.condition_keys()
        self.root_chain = _root_chain(plan)
        self.stack: List[Entry] = []
        self.running: Dict[str, Entry] = {}
        self.phase = IDLE
        self.barrier: Optional[_Barrier] = None
        self.failed: Set[str] = set()
        self.readmitted = 0                 # declarations withdrawn (robots heard again)
        self._readmitted_at: Dict[str, float] = {}   # when each was last readmitted
        self._incarnations: Dict[str, int] = {}   # the latest start heard of each teammate
        self._merges: Dict[str, int] = {}   # entry -> the latest merge generation joined
        self.counters = Counters()
        self.peer_stacks: Dict[str, Tuple[str, ...]] = {}
        # when each teammate was last heard and at which barrier (bite.liveness)
        self.liveness = Liveness(robot, self.team, config.failure_timeout)
        self.declared_me: Set[str] = set()   # teammates whose heartbeats leave this robot out
        self.halted_peers: Set[str] = set()
        self.departed: Set[str] = set()     # halted, then went quiet: not a failure
        self.answers = AnswerBook(robot, self.config.remember_barriers)
        self._unsettled: Set[str] = set()   # readmitted: compare stacks at its heartbeat
        self._pending_repairs: Set[str] = set()
        self._repaired: Set[Tuple[str, str]] = set()
        # completed barriers, READYs and COMMITs ahead of this robot (bite.barrierbook)
        self.book = BarrierBook(config.remember_barriers)
        self._restarts: Dict[str, int] = {}
        self._started: Dict[str, float] = {}
        self._requests = 0
        self._counter = 0
        self._now = 0.0
        self._next_heartbeat = 0.0
        self._join_by = 0.0
        self._restarted: Set[str] = set()   # teammates heard with a new incarnation
        # left out again and again: merge back later each time (bite.mergebackoff)
        self._backoff = MergeBackoff(config.retry_period, 2 * config.failure_timeout)
        self._merge_due: Optional[Tuple[float, str, Tuple[str, ...]]] = None
        self._out: List[object] = []

    # ----------------------------------------------------------------- inputs
    def start(self, now: float, rejoin: bool = False) -> List[object]:
        """Lines 0-4: the whole team runs the root; expand it.

        With `rejoin` (this robot's node was restarted while the team runs) it first
        listens: teammates that hear its new incarnation merge with it at the deepest
        entry they ran with it, and it takes the stack below that entry from their
        heartbeats. Heard by nobody within the startup grace, it starts at the root."""
        self._now = now
        self.liveness.expect_all(now, self.config.startup_grace)
        if rejoin:
            self.phase = JOINING
            self._join_by = now + self.config.startup_grace
            self._heartbeat()
        else:
            self._start_root()
        return self._flush()

    def _start_root(self) -> None:
        root = Entry(entry_ident("root", self.plan.root, self.team), self.plan.root,
                     self.team)
        self._push(root)
        self._heartbeat()

    def on_message(self, msg: TeamMsg, now: float) -> List[object]:
        """A message from the team channel (any kind; the engine keeps its own)."""
        self._advance(now)
        if msg.sender == self.robot:
            return self._flush()
        if msg.sender not in self.team:
            return self._drop("foreign_sender")
        if msg.kind == FACT:
            # knowledge, even from a robot declared failed: its knowledge base takes it too
            self._on_fact_message(msg)
        if msg.kind in ENGINE_KINDS:
            # Only the main node's own messages say that it runs: a robot's knowledge
            # base sends whatever its main node does (a DIGEST every second while
            # anything it sent is unacknowledged, and no ACK reaches it once the main
            # node that relays them died), and a team that counted it waited for ever
            # for a robot whose BITE.py had died (or, at the start of 32 robots,
            # declared failed one whose BITE.py was still starting, heard first through
            # its knowledge base).
            self.liveness.heard(msg.sender, now)
        known_start = self._incarnations.get(msg.sender, 0)
        # (0: a sender that does not say. Knowledge messages carry their knowledge
        # base's incarnation, not the main node's, and say nothing of this one's start.)
        starts = 0 if msg.kind in KNOWLEDGE_KINDS else msg.incarnation
        restarted = 0 < known_start < starts
        if restarted:
            self.liveness.restarted(msg.sender)
        self._incarnations[msg.sender] = max(starts, known_start)
        if self.phase == HALTED:
            # finished: it only answers late READYs, also of a robot it had as failed
            if msg.kind in ENGINE_KINDS:
                self.counters.count(self.counters.received, msg.kind)
            if msg.kind == READY:
                self._answer_late_ready(msg)
            return self._flush()
        if msg.sender in self.failed:
            if restarted:
                # remembered now: the heartbeat that readmits it may be a later one
                self._restarted.add(msg.sender)
            if msg.kind == HEARTBEAT and msg.phase == HALTED and \
                    msg.sender not in self.halted_peers:
                # that it finished is so whether or not it hears this robot: counted
                # (otherwise a robot holding the finished half failed never saw half the
                # team halt, and ran on alone once they had gone quiet)
                self.halted_peers.add(msg.sender)
                self._finish_with(msg.sender)
                if self.phase == HALTED:
                    return self._flush()
            if msg.kind != HEARTBEAT or (msg.heard and self.robot not in msg.heard):
                return self._drop("from_failed")
            self._readmit(msg.sender, msg.incarnation)
        elif restarted and msg.kind == HEARTBEAT:
            self._event("READMIT", None, f"robot '{msg.sender}' started again (incarnation "
                        f"{msg.incarnation}): it rejoins", causes.RESTARTED,
                        team=(msg.sender,))
            self._unsettled.add(msg.sender)
            self._restarted.add(msg.sender)
        if msg.kind not in ENGINE_KINDS:
            return self._flush()
        self.counters.count(self.counters.received, msg.kind)
        if msg.kind == HEARTBEAT:
            self.peer_stacks[msg.sender] = tuple(msg.stack)
            self.liveness.at_barrier(msg.sender, msg.barrier, now)
            if msg.phase == HALTED:
                # still waited for at barriers: it answers late READYs with COMMIT
                self.halted_peers.add(msg.sender)
            self._on_view(msg.sender, msg.team)
            if msg.answers:
                for mine, peer, theirs in self.answers.heard(msg.sender, msg.answers):
                    self._disagreement(mine, peer, theirs)
            if msg.sender in self.halted_peers and (msg.sender in self._unsettled or
                                                    msg.sender in self.declared_me):
                # it finished apart from this robot (heard again, or it left us out)
                self._unsettled.discard(msg.sender)
                self._finish_with(msg.sender)
            elif msg.sender in self._unsettled and self._reconcile(msg.sender):
                self._unsettled.discard(msg.sender)
        elif msg.kind == READY:
            self._on_ready(msg)
        elif msg.kind == COMMIT:
            self._on_commit(msg)
        return self._flush()

    def on_fact(self, fact: Fact, now: float) -> List[object]:
        """A fact version from the local knowledge base (conditions matter here)."""
        self._advance(now)
        if fact.key in self.condition_keys and self.facts.fuse(fact):
            self._react()
        return self._flush()

    def _on_fact_message(self, msg: TeamMsg) -> None:
        """A teammate's knowledge base sent facts to this robot: take the condition facts
        here, as on_fact would. The local knowledge base reads the same message and
        keeps the facts, but does not hand teammates' facts back (bite.kb.ToEngine): one
        process hop and two messages less per fact, and a termination the fact causes
        is noticed that hop earlier."""
        if self.robot in msg.recipients and \
                self.facts.fuse_all([f for f in msg.facts if f.key in self.condition_keys]):
            self._react()

    def on_allocate_answer(self, request: int, node: str, team: Sequence[str],
                           params: str, now: float) -> List[object]:
        """ALLOCATE's answer for this robot (lines 12-13)."""
        self._advance(now)
        barrier = self.barrier
        if barrier is None or barrier.request != request or barrier.kind != EXPAND:
            return self._flush()
        outcome = barrier.outcome or NO_OUTCOME
        asked, candidates = outcome.team, outcome.candidates
        new_team = tuple(sorted(set(team)))
        problem = answer_problem(self.robot, node, candidates, asked, new_team)
        if problem:
            return self._method_failed(
                f"allocation service '{self.plan.node(barrier.subject.node).allocate_method}'"
                f" of robot '{self.robot}', asked nodes {list(candidates)} currentTeam "
                f"{list(asked)}, answered node '{node}' newTeam {list(new_team)} params "
                f"'{params}': {problem}; it must answer for the robot it serves: one of the "
                "nodes, and a newTeam from currentTeam with that robot in it")
        parent = barrier.subject
        child = Entry(entry_ident(parent.ident, "/", node, new_team), node, new_team,
                      params, barrier.ident)
        self._decided(barrier, child)
        return self._flush()

    def on_vote_answer(self, request: int, node: str, params: str,
                       now: float) -> List[object]:
        """VOTE's answer (line 40): the next node for the same team; goto 4."""
        self._advance(now)
        barrier = self.barrier
        if barrier is None or barrier.request != request or barrier.kind != NEXT:
            return self._flush()
        outcome = barrier.outcome or NO_OUTCOME
        team, candidates = outcome.team, outcome.candidates
        problem = answer_problem(self.robot, node, candidates)
        if problem:
            return self._method_failed(
                f"vote service '{self.plan.node(barrier.subject.node).vote_method}' of "
                f"robot '{self.robot}', asked nodes {list(candidates)} currentTeam "
                f"{list(team)}, answered node '{node}' params '{params}': {problem}; it "
                "must answer one of the nodes")
        done = barrier.subject
        follower = Entry(entry_ident(done.ident, ">", node, team), node, team, params,
                         barrier.ident)
        self._decided(barrier, follower)
        return self._flush()

    def on_method_error(self, request: int, message: str, now: float) -> List[object]:
        """The allocate/vote service could not be called or failed."""
        self._advance(now)
        if self.barrier is not None and self.barrier.request == request:
            return self._method_failed(message)
        return self._flush()

    def on_behavior_exit(self, entry_id: str, code: int, now: float,
                         crash: Optional[CrashNote] = None) -> List[object]:
        """A behaviour process ended by itself: restart it per policy, or report it; the
        exception it crashed with, when it left one (`crash`), goes into the FAILURE."""
        self._advance(now)
        entry = self.running.get(entry_id)
        if entry is None:
            return self._flush()
        behavior = self.plan.node(entry.node).behavior
        if code == 0:
            self._event("FAILURE", entry, "behaviour returned by itself; the entry stays "
                        "on the stack until its termination conditions hold",
                        causes.BEHAVIOUR_RETURNED)
            return self._flush()
        error = crash.error if crash else ""
        crashed = (f"behaviour {behavior} crashed{crash.place() if crash else ''} "
                   f"(exit {code})" + (f": {error}" if error else ""))
        log = f" (log: {crash.log})" if crash and crash.log else ""
        tries = self._restarts.get(entry_id, 0)
        if tries < self.config.max_restarts:
            self._restarts[entry_id] = tries + 1
            self._event("FAILURE", entry, f"{crashed}; restart {tries + 1} of "
                        f"{self.config.max_restarts}{log}", causes.BEHAVIOUR_CRASHED,
                        error=error)
            self._out.append(StartEntry(entry, behavior))
            return self._flush()
        self._event("FAILURE", entry, f"{crashed}; gave up after {tries} restarts"
                    f"{' (the robot halts)' if self.config.on_gave_up == 'halt' else ''}"
                    f"{log}", causes.BEHAVIOUR_GAVE_UP, error=error)
        if self.config.on_gave_up == "halt" and self.phase != HALTED:
            self._halt(Halt(False, f"behaviour {behavior} of '{entry.node}' gave up after "
                            f"{tries} restarts" + (f": {error}" if error else "") + log,
                            causes.BEHAVIOUR_GAVE_UP))
        return self._flush()

    def on_abandon(self, reason: str, cause: str, now: float) -> List[object]:
        """The shell cannot go on (the ROS master is gone for good: causes.MASTER_LOST):
        halt, not ok, stopping every running entry."""
        self._advance(now)
        if self.phase != HALTED:
            self._halt(Halt(False, reason, cause))
        return self._flush()

    def on_tick(self, now: float) -> List[object]:
        """Time passed: heartbeats, retransmissions, failure detection."""
        self._advance(now)
        if now >= self._next_heartbeat:
            self._heartbeat()
        if self.phase == HALTED:
            return self._flush()
        if self.phase == JOINING and now >= self._join_by:
            self._start_root()             # nobody took it back: the team is new
        self._detect_failures()
        self._merge_back_if_due()
        barrier = self.barrier
        if barrier is not None and barrier.outcome is None and \
                now >= self._resend_at(barrier):
            barrier.resends += 1
            self._send_ready(barrier, again=True)
        return self._flush()

    def next_deadline(self) -> float:
        """When on_tick next has something to do (heartbeats go on while halted)."""
        deadline = self._next_heartbeat
        if self.phase == HALTED:
            return deadline
        barrier = self.barrier
        if barrier is not None and barrier.outcome is None:
            deadline = min(deadline, self._resend_at(barrier))
        if self._merge_due is not None:
            deadline = min(deadline, self._merge_due[0])
        silent_at, now = self.liveness.silent_at, self._now
        return min(deadline, min((silent_at(m, now) for m in self.team if m != self.robot and
                                  m not in self.failed and m not in self.departed),
                                 default=deadline))

    def _advance(self, now: float) -> None:
        """The clock moves to `now`. The shell calls in at least every heartbeat period
        (next_deadline), so a gap of half a failure timeout means this robot itself did
        not run (stopped, swapped out, starved): the teammates' silence in it is its own
        doing, and their failure and divergence clocks move on by the gap. Otherwise it
        would declare the whole team failed as it resumes, before it reads what they sent
        meanwhile."""
        gap = now - self._now
        if gap > self.config.failure_timeout / 2:
            self.liveness.shift(gap)
            if self.barrier is not None:
                self.barrier.entered += gap
        self._now = now

    # ---------------------------------------------------------- the algorithm
    def _push(self, entry: Entry) -> None:
        """PUSH then the expansion loop (lines 4-13) for the new top entry."""
        self.stack.append(entry)
        if self._check_termination():
            return
        children = self.plan.children.get(entry.node, ())
        if not children:
            self._settle()
            return
        self.phase = EXPANDING
        self._enter_barrier(EXPAND, entry, children, entry.team)

    def _settle(self) -> None:
        """Lines 14-18: stop what left the stack, start what is new, then monitor."""
        on_stack = {e.ident for e in self.stack}
        for ident in [i for i in self.running if i not in on_stack]:
            self._stop(self.running[ident], "no longer on the stack")
        for entry in self.stack:
            if entry.ident not in self.running:
                self.running[entry.ident] = entry
                self._started[entry.ident] = self._now
                self._out.append(StartEntry(entry, self.plan.node(entry.node).behavior))
                self._event("START", entry)
        self.barrier = None
        self.phase = MONITORING
        self._announce_stack()
        if self._check_termination():
            return
        while self._pending_repairs and self.phase == MONITORING:
            # in name order, as every teammate judges them: not a set's hash order,
            # which differs from one process to the next
            member = min(self._pending_repairs)
            self._pending_repairs.discard(member)
            self._judge_repair(member)

    def _react(self) -> None:
        """A condition fact changed: it may end an entry (barriers re-check on READYs)."""
        if self.phase in (HALTED, IDLE, JOINING):
            return
        self._check_termination()

    def _terminated(self, entry: Entry) -> bool:
        return self._ends(entry.node, self.facts.holds)

    def _check_termination(self) -> bool:
        """Lines 26-33: pop down to the top-most terminated entry; True if one was."""
        index = next((i for i, e in enumerate(self.stack) if self._terminated(e)), None)
        if index is None:
            return False
        done = self.stack[index]
        for entry in reversed(self.stack[index:]):
            if entry.ident in self.running:
                self._stop(entry, f"'{done.node}' terminated")
        del self.stack[index:]
        self.barrier = None
        followers = self.plan.followers.get(done.node, ())
        self.phase = VOTING
        self._enter_barrier(NEXT, done, followers, done.team)
        return True

    def _enter_barrier(self, kind: str, subject: Entry, options: Sequence[str],
                       members: Tuple[str, ...], merge: bool = False,
                       going_on: Tuple[str, ...] = ()) -> None:
        """waitForTeam with INFORM: announce candidates and condition facts, then wait."""
        ident = barrier_name(kind, subject.ident)
        # The READY is a snapshot, fixed once made: retransmissions repeat it exactly, so
        # every member counts the same facts from this robot.
        excluded = set() if merge else set(self.failed) & set(members)
        # the READY names the members this robot waits for: one left out learns it
        # (at a merge of the root, the nodes are the one this robot ran at the bottom)
        mine = TeamMsg(sender=self.robot, kind=READY, barrier=ident,
                       team=tuple(m for m in members if m not in excluded),
                       nodes=going_on if merge and at_root(subject.ident)
                       else self._qualifying(options, self.facts.holds),
                       facts=self._my_facts())
        barrier = _Barrier(ident, kind, subject, members, mine, tuple(options),
                           entered=self._now, merge=merge, excluded=excluded)
        early = self.book.take_early(ident)
        if early is not None:
            barrier.readies.update(early.readies)
            barrier.counts.update(early.counts)
            barrier.nodes.update(early.nodes)
        barrier.readies[self.robot] = mine.facts
        barrier.nodes[self.robot] = mine.nodes
        self.barrier = barrier
        if len(members) > 1:
            self._send_ready(barrier)
        commit = self.book.take_early_commit(ident)
        if commit is not None:
            self._decide(barrier, commit)
        else:
            self._try_complete(barrier)

    def _my_facts(self) -> Tuple[Fact, ...]:
        return tuple(self.facts.believed_facts(self.condition_keys))

    def _qualifying(self, options: Sequence[str],
                    holds: Callable[[str], bool]) -> Tuple[str, ...]:
        """The options whose preconditions all hold (TEST, lines 7, 11, 34, 38)."""
        return tuple(n for n in options
                     if all(holds(c) for c in self.plan.node(n).preconds))

    def _send_ready(self, barrier: _Barrier, again: bool = False) -> None:
        """Send this robot's READY at `barrier`; a READY that changed (`again` false)
        starts its retransmissions over at the shortest wait."""
        barrier.last_sent = self._now
        if not again:
            barrier.resends = 0
        self._send(barrier.mine)

    def _resend_at(self, barrier: _Barrier) -> float:
        """When this robot's READY at `barrier` is sent again: a retry period after the
        last send, twice as long after each unanswered retransmission, but never longer
        than a heartbeat period; never while the robot, left out of the barrier, waits
        to merge back from it (each READY there only draws COMMITs it has had).

        Retransmissions are for READYs lost on the way (a lossy link, a connection not
        yet made). A barrier that waits long waits for a slow or failing teammate,
        which more READYs do not hasten: at a fixed retry period a 32-robot team whose
        members all wait sends each of them five READYs a second, every one read by
        every robot, and the cores that would let the slow teammate catch up read
        them instead (bench scale 32, 2026-12-17). A heartbeat period bounds the extra
        wait a lost READY costs, as a lost heartbeat costs its news."""
        due = self._merge_due
        if due is not None and due[1] == barrier.ident:
            return due[0]
        cap = max(self.config.retry_period, self.config.heartbeat_period)
        wait = min(self.config.retry_period * 2 ** min(barrier.resends, 32), cap)
        return barrier.last_sent + wait

    def _try_complete(self, barrier: _Barrier) -> None:
        if barrier.outcome is not None or barrier.left_out_by - self.failed:
            return    # (a teammate decides this without us: its COMMIT tells how)
        if all(m in barrier.readies or not self._awaited(m, barrier)
               for m in barrier.members):
            self._decide(barrier, self._outcome(barrier))

    def _awaited(self, member: str, barrier: _Barrier) -> bool:
        """Whether `barrier` waits for `member`'s READY: not once it departed, nor once
        it failed, except at a merge whose READYs name it, for one failure timeout:
        the teammate that started the merge has just readmitted it, and this robot is
        about to (deciding without it would split the merge); if it failed indeed,
        the wait ends."""
        if member in self.departed or (member in barrier.excluded and not barrier.merge):
            return False
        if member not in self.failed:
            return True
        return barrier.merge and any(member in t for t in barrier.counts.values()) and \
            self._now - barrier.entered < self.liveness.timeout_of(member, self._now)

    def _outcome(self, barrier: _Barrier) -> Outcome:
        """C computed from what the barrier collected, alike on every member.

        The condition facts of all counted READYs are merged by Lamport order (the latest
        version of each key wins, whatever FUSE policy the knowledge base uses), and the
        options whose preconditions hold in that merged view are the candidates.
        """
        merged: Dict[str, Fact] = {}
        # READYs name whom their senders wait for. One that leaves this robot out is
        # from a teammate deciding without it: not counted. A member another counted
        # READY leaves out is left out here too: that teammate decides without it, and
        # both must decide alike (the one left out merges later).
        counts = dict(barrier.counts, **{self.robot: barrier.mine.team})
        with_me = [m for m in barrier.members if m in barrier.readies and
                   self.robot in counts.get(m, (self.robot,))]
        team = tuple(m for m in with_me if all(m in counts.get(r, (m,))
                                               for r in with_me if r != m))
        for member in team:
            for fact in barrier.readies[member]:
                held = merged.get(fact.key)
                if held is None or (fact.clock, fact.origin) > (held.clock, held.origin):
                    merged[fact.key] = fact
        def holds(key: str) -> bool:
            return key in merged and merged[key].value == TRUE
        candidates = self._qualifying(barrier.options, holds)
        if barrier.kind == NEXT and self._ended_at_once(barrier.subject):
            candidates = tuple(c for c in candidates if not self._ends(c, holds))
        if barrier.merge and at_root(barrier.subject.ident):
            # the parts share no entry: each may go on with the root-chain node it ran
            # at the bottom of its stack (the root itself, run without testing its
            # preconditions, or a follower voted when they held), as its READY names
            going_on = {n for m in team for n in barrier.nodes.get(m, ())}
            candidates = tuple(n for n in self.root_chain
                               if n in candidates or n in going_on)
        return Outcome(team, candidates, tuple(merged[k] for k in sorted(merged)))

    def _ends(self, node: str, holds: Callable[[str], bool]) -> bool:
        """Whether `node`'s termination conditions all hold (it has some) by `holds`."""
        conds = self.plan.node(node).termconds
        return bool(conds) and all(holds(c) for c in conds)

    def _ended_at_once(self, entry: Entry) -> bool:
        """Whether `entry` was chosen while its termination conditions already held, in
        the facts of the barrier that chose it: it ended as soon as it began. After such
        an entry, the vote leaves out followers that would end at once too. Without
        this, facts no behaviour gets to change (two parts merged, one in the attack,
        the other past it: Attack, EnemyDestroyed and the odd count all true) make the
        team vote round initialize -> attack -> initialize with no time in between,
        forever, as the original would; with it, the chain stops after one such entry
        and goes on, or ends, from what the facts allow. Every member decides alike:
        both facts are those of completed barriers, the same on each."""
        outcome = self.book.outcome(entry.origin)
        if outcome is None:
            return False
        chosen = {f.key: f.value for f in outcome.facts}
        return self._ends(entry.node, lambda key: chosen.get(key) == TRUE)

    def _decide(self, barrier: _Barrier, outcome: Outcome) -> None:
        """The barrier completed: call the method on C, or handle an empty C."""
        barrier.outcome = outcome
        self.book.complete(barrier.ident, outcome)
        team, candidates, facts = outcome.team, outcome.candidates, outcome.facts
        # Hold what the decision was computed from: a member that decided by COMMIT
        # must not act on an older belief than its teammates (INFORM of the barrier).
        new = self.facts.fuse_all(facts)
        if new:
            self._out.append(Inform(tuple(new)))
        subject = self.plan.node(barrier.subject.node)
        if not candidates:
            self._no_candidates(barrier)
            return
        self._requests += 1
        barrier.request = self._requests
        if barrier.kind == EXPAND:
            self._out.append(CallAllocate(barrier.request, subject.allocate_method,
                                          candidates, team))
            return
        method = subject.vote_method or next(
            (self.plan.node(n).vote_method for n in barrier.options
             if self.plan.node(n).vote_method), "")
        if method:
            self._out.append(CallVote(barrier.request, method, candidates, team))
        else:     # a merge at a root without followers: its one node is the answer
            self._out.extend(self.on_vote_answer(barrier.request, candidates[0], "",
                                                 self._now))

    def _no_candidates(self, barrier: _Barrier) -> None:
        """No child qualifies: the entry runs as a leaf. No follower: line 42 or Halt."""
        if barrier.kind == EXPAND:
            self._event("DECISION", barrier.subject, f"{barrier.ident}: no child's "
                        "preconditions hold; the entry runs without children",
                        causes.NO_CHILD, barrier.ident)
            self._settle()
            return
        self._event("DECISION", barrier.subject, f"{barrier.ident}: no follower's "
                    "preconditions hold", causes.NO_FOLLOWER, barrier.ident)
        if self.stack:
            self._settle()
        else:
            self._halt(Halt(True, "plan finished", causes.PLAN_FINISHED))

    def _decided(self, barrier: _Barrier, entry: Entry) -> None:
        """This robot's answer at `barrier` is `entry`: push it (goto 4), then compare
        the answer with those teammates already announced for the same barrier."""
        self._event("DECISION", entry, barrier.ident, barrier=barrier.ident)
        self.barrier = None
        asked = barrier.outcome.team if barrier.outcome else entry.team
        mine = Answer(barrier.ident, entry.ident, entry.node, entry.team, asked)
        contradictions = self.answers.decided(mine)
        self._push(entry)
        for _mine, peer, theirs in contradictions:
            self._disagreement(mine, peer, theirs)

    # ------------------------------------------------------- disagreements
    def _disagreement(self, mine: Answer, peer: str, theirs: Answer) -> None:
        """Two answers at one barrier that contradict each other (bite.answerbook names
        each once) are a disagreement of the methods, never a failure: report it, and
        each robot keeps its own answer; the entry this robot pushed goes on without
        `peer`, who did not join it (nor waits for it: its barriers never come)."""
        kind = "allocation" if kind_of(mine.barrier) == EXPAND else "vote"
        rule = (f"'{self.robot}' goes on without '{peer}' in '{mine.node}'"
                if peer in mine.team else f"'{self.robot}' goes on in '{mine.node}'")
        # the event names this robot's answer as it gave it (its entry on the stack
        # may have gone on without someone since), with its params
        pushed = next((e for e in self.stack if e.ident == mine.ident), None)
        entry = Entry(mine.ident, mine.node, mine.team, pushed.params if pushed else "",
                      origin=mine.barrier)
        self._event("DISAGREEMENT", entry,
                    f"the {kind} answers at barrier '{mine.barrier}' disagree: "
                    f"{mine.describe(self.robot)}; {theirs.describe(peer)}; each robot "
                    f"keeps its own answer: {rule}",
                    causes.ALLOCATION if kind == "allocation" else causes.VOTE, mine.barrier,
                    peer=peer)
        if peer in mine.team:
            self._leave_out(mine.ident, peer)

    def _leave_out(self, ident: str, member: str) -> None:
        """Entry `ident` goes on without `member`. Nothing that came of it can name
        `member` (its barriers count only members that came), so only the entry itself
        and a barrier it is the subject of (its expansion, or the vote after it) shrink."""
        for index, entry in enumerate(self.stack):
            if entry.ident == ident and member in entry.team:
                self._set_team(index, tuple(m for m in entry.team if m != member))
        barrier = self.barrier
        if barrier is not None and barrier.subject.ident == ident and \
                member in barrier.members:
            barrier.members = tuple(m for m in barrier.members if m != member)
            self._try_complete(barrier)

    def _method_failed(self, message: str) -> List[object]:
        """A method gave no usable answer: report it and halt this robot (non-zero)."""
        self._event("FAILURE", self.stack[-1] if self.stack else None, message,
                    causes.METHOD_FAILED,
                    self.barrier.ident if self.barrier is not None else "", team=self.team)
        self._halt(Halt(False, message, causes.METHOD_FAILED))
        return self._flush()

    def _halt(self, halt: Halt) -> None:
        for entry in list(self.running.values()):
            self._stop(entry, "halt")
        self.stack.clear()
        self.barrier = None
        self.phase = HALTED
        self._event("HALT", None, halt.reason, halt.cause, team=self.team)
        self._heartbeat()
        self._out.append(halt)

    # ------------------------------------------------------------- messages
    def _on_ready(self, msg: TeamMsg) -> None:
        facts = tuple(f for f in msg.facts if f.key in self.condition_keys)
        new = self.facts.fuse_all(facts)
        if new:
            self._out.append(Inform(tuple(new)))
        if msg.barrier in self.book:
            self._answer_late_ready(msg)
        elif self.barrier is not None and self.barrier.ident == msg.barrier:
            if self.barrier.merge and self.barrier.outcome is None and \
                    self.robot in msg.team:
                # a merge its starters named with more members: wait for them too
                self._widen_merge(msg.barrier, msg.team, 0)
            if msg.sender in self.barrier.members:
                if self.barrier.outcome is None and (self.barrier.merge or msg.sender
                                                     not in self.barrier.excluded):
                    self.barrier.readies.setdefault(msg.sender, facts)
                    self.barrier.nodes.setdefault(msg.sender, tuple(msg.nodes))
                    if self.robot not in msg.team and not self.barrier.merge:
                        self.barrier.left_out_by.add(msg.sender)
                    self.barrier.counts[msg.sender] = tuple(msg.team)   # (merges widen)
            else:
                # counted, and nothing else lost: its facts were informed above
                self.counters.count(self.counters.dropped, "not_a_member")
        else:
            self.book.early_ready(msg.barrier, msg.sender, facts, tuple(msg.nodes),
                                  tuple(msg.team))
            if self._repair_from_ready(msg.barrier) or \
                    self._join_merge(msg.barrier, msg.team):
                return
        if new:
            self._react()
        if self.barrier is not None:
            self._try_complete(self.barrier)

    def _answer_late_ready(self, msg: TeamMsg) -> None:
        outcome = self.book.outcome(msg.barrier)
        if outcome is None:
            return
        again = self.book.late_again(msg.barrier, msg.sender, self._now,
                                     self.config.retry_period)
        if not again and self.robot not in first_answerers(msg.sender, outcome.team):
            return
        if not self.book.answer_due(msg.barrier, msg.sender, self._now,
                                    self.config.retry_period):
            return
        self._send(TeamMsg(sender=self.robot, kind=COMMIT, barrier=msg.barrier,
                           team=outcome.team, nodes=outcome.candidates,
                           facts=outcome.facts))

    def _on_commit(self, msg: TeamMsg) -> None:
        barrier = self.barrier
        if msg.team and self.robot not in msg.team and barrier is not None and \
                barrier.ident == msg.barrier and barrier.outcome is None:
            live = [m for m in barrier.members if m != self.robot and
                    m not in self.halted_peers and self._awaited(m, barrier)]
            if msg.sender in self.halted_peers and not msg.nodes and \
                    (not live or self._half_halted()):
                # the team found nothing to go on with while this robot was out, and
                # has finished: so does this robot (it ends the plan, or runs the
                # entry as a leaf), as with _finish_with
                facts = tuple(f for f in msg.facts if f.key in self.condition_keys)
                self._decide(barrier, Outcome(tuple(msg.team), (), facts))
            elif msg.sender in self.halted_peers:
                # it went on without this robot and has finished since: nothing to
                # merge with, nor wait for
                self.departed.add(msg.sender)
                barrier.left_out_by.discard(msg.sender)
                self._try_complete(barrier)
            else:
                self._left_out(msg)
            return
        if not msg.team or self.robot not in msg.team:
            self._drop("bad_commit")
            return
        facts = tuple(f for f in msg.facts if f.key in self.condition_keys)
        outcome = Outcome(tuple(msg.team), tuple(msg.nodes), facts)
        if barrier is not None and barrier.ident == msg.barrier:
            if barrier.outcome is None:
                self._decide(barrier, outcome)
        elif msg.barrier not in self.book:
            self.book.early_commit(msg.barrier, outcome)

    # ------------------------------------------------------------ liveness
    def _announce_stack(self) -> None:
        """The stack changed: tell the team by a heartbeat soon, not at once.

        Teammates decide at about the same moment; a heartbeat sent by the first one to
        settle would reach the others while they still decide, one more message for
        each of them to read in the busiest moment of a transition. Nothing there waits
        for it (repair and routing read stacks on a scale of the failure timeout)."""
        soon = self._now + min(self.config.stack_announce_delay,
                               self.config.heartbeat_period)
        self._next_heartbeat = min(self._next_heartbeat, soon)

    def _heartbeat(self) -> None:
        self._next_heartbeat = self._now + self.config.heartbeat_period
        stack = tuple(StackItem(e.node, e.ident, e.team, self._started.get(e.ident, 0.0))
                      .format() for e in self.stack if e.ident in self.running)
        view = tuple(m for m in self.team if m not in self.failed) if self.failed else ()
        self._send(TeamMsg(sender=self.robot, kind=HEARTBEAT, stack=stack, team=view,
                           barrier=self.barrier.ident if self.barrier else "",
                           phase=self.phase,
                           answers=self.answers.recent(e.origin for e in self.stack),
                           heard=self._heard()))

    def _heard(self) -> Tuple[str, ...]:
        """The teammates this robot heard within the failure timeout, itself first;
        empty when it hears everyone (the usual case, so heartbeats stay short). A robot
        declared failed is readmitted only once it hears its declarer again: a one-way
        link must not make a robot count a teammate that cannot hear it."""
        return self.liveness.hears(self._now)

    def _detect_failures(self) -> None:
        for member in self.team:
            if member == self.robot or member in self.failed or member in self.departed:
                continue
            timeout = self.liveness.timeout_of(member, self._now)
            if self.liveness.silent(member, self._now):
                if member in self.halted_peers:
                    # done lingering, and this robot is still not done with it: apart
                    self.departed.add(member)
                    self._finish_with(member, gone=True)
                    if self.phase == HALTED:
                        return
                    continue
                self._declare_failed(member, f"robot '{member}' silent for more than "
                                             f"{timeout:.3g} s: declared failed",
                                     causes.ROBOT_SILENT)
        barrier = self.barrier
        if barrier is not None and barrier.outcome is None:
            for member in self.waiting_for():
                elsewhere = self._diverged(member, barrier)
                timeout = self.liveness.timeout_of(member, self._now)
                if elsewhere is not None:
                    self._declare_failed(
                        member, f"robot '{member}' is heard but has been at barrier "
                                f"'{elsewhere or 'none'}', not '{barrier.ident}', for "
                                f"more than {DIVERGED * timeout:g} s: declared failed",
                        causes.ROBOT_DIVERGED)
        if self.barrier is not None:
            self._try_complete(self.barrier)

    def _diverged(self, member: str, barrier: _Barrier) -> Optional[str]:
        """The barrier `member` is at (its heartbeats, "" for none) if it will never come
        to `barrier`, where this robot waits for it; None otherwise.

        It will not if it has been elsewhere all along for DIVERGED failure timeouts: at
        a barrier that is not this one and not one this robot decided (behind, it waits
        for its method or a COMMIT). Ahead of this robot, it answers its READYs with a
        COMMIT within a few retries; the wait is long enough for that on a lossy
        network."""
        if member in self.halted_peers:
            return None
        # judged afresh from its readmission: a teammate readmitted while still
        # elsewhere is otherwise declared failed again at once and readmitted at its
        # next heartbeat, over and over (each time an event, a heartbeat to the team
        # and a repair; at 32 robots on two cores, a thousand of each in two minutes)
        since = max(barrier.entered, self._readmitted_at.get(member, barrier.entered))
        return self.liveness.elsewhere(member, barrier.ident, since, self.book, self._now)

    def _on_view(self, sender: str, view: Sequence[str]) -> None:
        """`sender` counts the members in `view` (empty: the whole team). A teammate
        that left this robot out readmits it once they hear each other again (its
        heartbeats say whom it hears), so this robot goes on and waits to be merged."""
        if not view or self.robot in view:
            self.declared_me.discard(sender)
        else:
            self.declared_me.add(sender)

    def _declare_failed(self, member: str, detail: str, cause: str) -> None:
        """`member` is out of the team until it is heard again (_readmit): report,
        repair, and tell the team at once by a heartbeat (teammates may be waiting for
        it at a barrier)."""
        self.failed.add(member)
        barrier = self.barrier
        if barrier is not None and not barrier.merge and barrier.outcome is None:
            barrier.excluded.add(member)
            barrier.left_out_by.discard(member)
            barrier.mine = replace(barrier.mine, team=tuple(
                m for m in barrier.mine.team if m != member))
            barrier.resends = 0     # the changed READY goes out at the next retry
        self._event("FAILURE", None, detail, cause,
                    barrier.ident if barrier is not None else "", team=(member,))
        self._next_heartbeat = min(self._next_heartbeat, self._now)
        self._repair(member)

    # ------------------------------------------------------ team maintenance
    def _repair(self, member: str) -> None:
        """`member` failed: re-allocate the level where it ran a child alone.

        A repair READY already received for this failure pulls this robot in whatever it
        judged; otherwise it judges from the member's last heartbeat, once monitoring."""
        for index, entry in enumerate(self.stack):
            if member in entry.team and \
                    self.book.has_early(barrier_name(EXPAND,
                                                     repair_subject(entry.ident, member))):
                self._start_repair(index, member)
                return
        if self.phase != MONITORING:
            self._pending_repairs.add(member)
            return
        self._judge_repair(member)

    def _judge_repair(self, member: str) -> None:
        items = parse_stack(self.peer_stacks.get(member, ())) or []
        idents = [item.ident for item in items]
        for index, entry in enumerate(self.stack):
            if member not in entry.team or not self.plan.children.get(entry.node) or \
                    (entry.ident, member) in self._repaired:
                continue
            mine = self.stack[index + 1] if index + 1 < len(self.stack) else None
            if mine is not None and member in mine.team:
                continue            # we share the child: its other members go on
            if entry.ident in idents and idents.index(entry.ident) + 1 < len(items):
                child = items[idents.index(entry.ident) + 1]
                if child.team != (member,):
                    continue        # its sub-team still has members
            self._start_repair(index, member)
            return

    def _take_back(self, member: str) -> bool:
        """`member` started again and remembers nothing: merge with it at the deepest
        entry it ran with us (the bottom one if it was left out of all)."""
        if not self.stack:
            return False
        self._restarted.discard(member)
        index = max((i for i, e in enumerate(self.stack) if member in e.team), default=0)
        self._start_merge(index, self._merges.get(self.stack[index].ident, 0) + 1,
                          (member,))
        return True

    def _start_repair(self, index: int, member: str) -> None:
        entry = self.stack[index]
        survivors = tuple(m for m in entry.team if m not in self.failed and m != member)
        if self.robot not in survivors:
            return
        self._repaired.add((entry.ident, member))
        self._cut_above(index, f"re-allocating '{entry.node}' without '{member}'")
        self._set_team(index, survivors)
        self.phase = EXPANDING
        subject = Entry(repair_subject(entry.ident, member), entry.node, survivors,
                        entry.params)
        self._enter_barrier(EXPAND, subject, self.plan.children[entry.node], survivors)

    def _repair_from_ready(self, barrier: str) -> bool:
        """A READY for a repair barrier we have not entered: join if we can tell which."""
        for index, entry in enumerate(self.stack):
            for member in entry.team:
                if member in self.failed and barrier_name(EXPAND, repair_subject(
                        entry.ident, member)) == barrier \
                        and (entry.ident, member) not in self._repaired:
                    self._start_repair(index, member)
                    return True
        return False

    # ------------------------------------------------------------- healing
    def _readmit(self, member: str, incarnation: int) -> None:
        """`member`, declared failed, is heard again and hears this robot: the
        declaration is withdrawn, and its stack is compared with ours at its heartbeat
        (_reconcile). Its later failures are judged afresh (on a link that stalls,
        after longer silences: bite.liveness)."""
        self.failed.discard(member)
        self.departed.discard(member)
        self._pending_repairs.discard(member)
        self._repaired = {(e, m) for e, m in self._repaired if m != member}
        self.readmitted += 1
        self._readmitted_at[member] = self._now
        self._unsettled.add(member)
        self._event("READMIT", None,
                    f"robot '{member}' is heard again (incarnation {incarnation}) and "
                    "hears this robot: readmitted", causes.HEARD_AGAIN, team=(member,))
        self._next_heartbeat = min(self._next_heartbeat, self._now)

    def _reconcile(self, member: str) -> bool:
        """A readmitted `member` told its stack: merge with it at the shallowest entry
        both run where one of the two left the other out (the level repaired without
        it, or where a split went apart). Where nothing left anyone out, the two are in
        step already, or one is behind and is merged when a COMMIT leaves it out.
        False when it cannot tell yet (either stack is still empty)."""
        if self.phase in (HALTED, IDLE, JOINING):
            return self.phase != JOINING
        if member in self._restarted:
            return self._take_back(member)
        known = self.liveness.barrier_of(member)
        if known is not None and self._join_merge(known, ()):
            return True
        items = parse_stack(self.peer_stacks.get(member, ())) or []
        if not self.stack:
            return False                   # judged once this robot runs something
        if not items:
            if known is None or known == "" or known in self.book or \
                    (self.barrier is not None and self.barrier.ident == known):
                return False
            # it decides at a barrier this robot never came to, with nothing below it
            self._start_root_merge(self._merges.get(ROOT, 0) + 1, ())
            return True
        theirs = {item.ident: item for item in items}
        for index, entry in enumerate(self.stack):
            item = theirs.get(entry.ident)
            if item is None:
                if index == 0:             # not even the bottom: merge at the root
                    self._start_root_merge(self._merges.get(ROOT, 0) + 1, items[0].team)
                return True
            if set(entry.team) != set(item.team) and \
                    (member not in entry.team or self.robot not in item.team):
                self._start_merge(index, self._merges.get(entry.ident, 0) + 1, item.team)
                return True
            above = self.stack[index + 1] if index + 1 < len(self.stack) else None
            answer = self.answers.mine(above.origin) if above is not None else None
            if answer is not None and above.ident not in theirs and \
                    member in entry.team and member not in answer.asked:
                # the level's last decision was taken without it
                self._start_merge(index, self._merges.get(entry.ident, 0) + 1, item.team)
                return True
        return True

    def _join_merge(self, barrier: str, team: Sequence[str]) -> bool:
        """`barrier` is a merge of an entry on this robot's stack, newer than any it
        joined: join it (True), with the members its READY names."""
        merge = parse_merge(barrier)
        if merge is None:
            return False
        if merge.entry == ROOT:
            if merge.generation <= self._merges.get(ROOT, 0) or \
                    (team and self.robot not in team):
                return False
            self._start_root_merge(merge.generation, team)
            return True
        if self.phase == JOINING:
            self._adopt_stack(merge.entry)
        index = next((i for i, e in enumerate(self.stack) if e.ident == merge.entry), None)
        if index is None or merge.generation <= self._merges.get(merge.entry, 0) or \
                (team and self.robot not in team):
            return False
        self._start_merge(index, merge.generation, team)
        return True

    def _adopt_stack(self, ident: str) -> None:
        """Restarted, this robot is merged back at entry `ident`: the entries up to it
        are those a teammate's heartbeat shows (their params, its own, are lost)."""
        for stack in self.peer_stacks.values():
            items = parse_stack(stack) or []
            idents = [item.ident for item in items]
            if ident in idents:
                self.stack = [Entry(item.ident, item.node, item.team)
                              for item in items[:idents.index(ident) + 1]]
                return

    def _start_merge(self, index: int, generation: int, others: Sequence[str]) -> None:
        """Merge at `self.stack[index]`: stop what runs above it, and expand it again
        with the members both sides count, under a barrier every member names alike
        (the entry and how many merges it had). Entries only one side ran are stopped
        either way; the new allocation decides from the knowledge both bring."""
        entry = self.stack[index]
        # a member this robot has as failed stays in when the merge's starter names it
        members = tuple(sorted(set(others) | (set(entry.team) - self.failed)))
        if self.robot not in members:
            return
        if self._widen_merge(merge_prefix(EXPAND, entry.ident), members, generation):
            return
        self._merges[entry.ident] = generation
        self._cut_above(index, f"merging the team at '{entry.node}'")
        kept = self._set_team(index, members)
        subject = Entry(merge_subject(entry.ident, generation), entry.node, members,
                        entry.params)
        barrier = barrier_name(EXPAND, subject.ident)
        self._event("MERGE", kept, f"{barrier}: the team expands '{entry.node}' again "
                    f"as one, with {list(members)}", causes.MERGE_ENTRY, barrier)
        self.phase = EXPANDING
        self._enter_barrier(EXPAND, subject, self.plan.children.get(entry.node, ()),
                            members, merge=True)

    def _start_root_merge(self, generation: int, others: Sequence[str]) -> None:
        """The two sides share no entry (each chose the next node at the root level
        without the other): stop everything, and vote together on the root chain's
        node to go on with, as after a terminated root entry."""
        members = tuple(sorted(set(others) | {
            m for m in self.team if m not in self.failed and m not in self.halted_peers
            and m not in self.departed}))
        if self._widen_merge(merge_prefix(NEXT, ROOT), members, generation):
            return
        self._merges[ROOT] = generation
        bottom = (self.stack[0].node,) if self.stack else ()
        for entry in reversed(self.stack):
            if entry.ident in self.running:
                self._stop(entry, "merging the team at the root")
        self.stack.clear()
        subject = Entry(merge_subject(ROOT, generation), self.plan.root, members)
        barrier = barrier_name(NEXT, subject.ident)
        self._event("MERGE", None, f"{barrier}: the team chooses the root's node again "
                    f"as one, with {list(members)}", causes.MERGE_ROOT, barrier,
                    team=members, node=self.plan.root)
        self.phase = VOTING
        self._enter_barrier(NEXT, subject, self.root_chain, members, merge=True,
                            going_on=bottom)

    def _half_halted(self) -> bool:
        """Half the team or more (this robot, running, is in the team) has halted."""
        return 2 * len(self.halted_peers) >= len(self.team)

    def _finish_with(self, peer: str, gone: bool = False) -> None:
        """`peer` halted while this robot was apart from it (heard again halted, or
        `gone` quiet after its linger with this robot still running). Once half the
        team or more has, the team finished the plan while this robot was apart (the
        rest still running were apart with it, and finish alike): it finishes too.
        Half is enough: two halves of a split that hear each other again after one
        finished cannot merge any more, and the other half would run the plan again as
        a team of its own. A peer that was at the barrier this robot waits at answers
        its READYs with the COMMIT that ended the plan: that one is waited for, so the
        robot ends with the team's own last decision."""
        if self.phase == HALTED or not self._half_halted():
            return
        barrier = self.barrier
        if not gone and barrier is not None and barrier.outcome is None and \
                peer in barrier.readies:
            return   # it was at this barrier: the COMMIT it answers our READYs with tells
        self._event("MERGE", None, f"robot '{peer}' and half the team or more finished the "
                    "plan while this robot was apart: so does it", causes.FINISHED_APART,
                    team=self.team)
        self._halt(Halt(True, "plan finished", causes.PLAN_FINISHED))

    def _widen_merge(self, prefix: str, members: Sequence[str], generation: int) -> bool:
        """This robot already waits at an undecided merge of the same entry: the new
        members join that one (True) instead of a newer merge that would stop it,
        unless the newer one's generation is higher. Generations only go up, so two
        parts that started merges of one entry apart (one counted a merge the other
        never saw) meet at the higher one."""
        barrier = self.barrier
        if barrier is None or not barrier.merge or barrier.outcome is not None or \
                not barrier.ident.startswith(prefix):
            return False
        waiting_at = barrier.ident[len(prefix):]
        if waiting_at.isdigit() and int(waiting_at) < generation:
            return False
        wider = tuple(sorted(set(barrier.members) | set(members)))
        if wider != barrier.members:
            barrier.members = wider
            barrier.mine = replace(barrier.mine, team=wider)
            self._send_ready(barrier)
            merge = parse_merge(barrier.ident)
            for index, entry in enumerate(self.stack):
                if merge is not None and entry.ident == merge.entry:
                    self._set_team(index, wider)
        return True

    def _left_out(self, msg: TeamMsg) -> None:
        """The barrier this robot waits at was decided without it (its teammates took
        it for failed meanwhile): merge at the entry the barrier is about, at once the
        first time, later if it keeps happening (bite.mergebackoff)."""
        if self._merge_due is not None and self._merge_due[1] == msg.barrier:
            return          # already due to merge back from this barrier
        wait = self._backoff.delay(self.stack[-1].ident if self.stack else ROOT, self._now)
        if wait > 0:
            self._merge_due = (self._now + wait, msg.barrier, tuple(msg.team))
            return
        self._merge_back(msg.team)

    def _merge_back(self, team: Sequence[str]) -> None:
        if not self.stack:
            self._start_root_merge(self._merges.get(ROOT, 0) + 1, team)
            return
        top = self.stack[-1]
        self._start_merge(len(self.stack) - 1, self._merges.get(top.ident, 0) + 1, team)

    def _merge_back_if_due(self) -> None:
        """A merge back put off by _left_out, if the robot still waits at the barrier it
        was left out of (otherwise the team took it back meanwhile)."""
        due = self._merge_due
        if due is None or self._now < due[0]:
            return
        self._merge_due = None
        barrier = self.barrier
        if barrier is not None and barrier.ident == due[1] and barrier.outcome is None:
            self._merge_back(due[2])

    # ------------------------------------------------------------- helpers
    def _cut_above(self, index: int, reason: str) -> None:
        """Stop and pop every entry above `self.stack[index]`."""
        for above in reversed(self.stack[index + 1:]):
            if above.ident in self.running:
                self._stop(above, reason)
        del self.stack[index + 1:]

    def _set_team(self, index: int, team: Tuple[str, ...]) -> Entry:
        """`self.stack[index]` goes on with `team` (running or not)."""
        kept = replace(self.stack[index], team=team)
        self.stack[index] = kept
        if kept.ident in self.running:
            self.running[kept.ident] = kept
        return kept

    def _stop(self, entry: Entry, reason: str) -> None:
        if self.running.pop(entry.ident, None) is None:
            return
        self._started.pop(entry.ident, None)
        self._out.append(StopEntry(entry, self.plan.node(entry.node).behavior, reason))
        self._event("STOP", entry, reason)

    def _event(self, kind: str, entry: Optional[Entry], detail: str = "", cause: str = "",
               barrier: str = "", team: Tuple[str, ...] = (), node: str = "",
               peer: str = "", error: str = "") -> None:
        """An event about the stack entry `entry`; one about robots (a failure, a
        readmission, the halt) has no entry and names them in `team`, and a merge at
        the root names the root's `node` and the members, before any entry exists. A
        disagreement names the teammate whose answer contradicts this robot's, `peer`."""
        if entry is not None:
            node, team = entry.node, entry.team
        behavior = self.plan.node(node).behavior if node else ""
        self._out.append(EngineEvent(
            kind, node, behavior, team, entry.params if entry else "",
            entry.ident if entry else "", detail, cause, barrier, peer, error))

    def _send(self, msg: TeamMsg) -> None:
        self._counter += 1
        stamped = replace(msg, counter=self._counter, incarnation=self.incarnation,
                          stamp=self._now)
        self.counters.count(self.counters.sent, msg.kind)
        self._out.append(Send(stamped))

    def _drop(self, cause: str) -> List[object]:
        self.counters.count(self.counters.dropped, cause)
        return self._flush()

    def _flush(self) -> List[object]:
        out, self._out = self._out, []
        return out

    # ------------------------------------------------------------- views
    def peers_done(self) -> bool:
        """Every teammate has halted: nobody can still need our COMMITs or heartbeats.
        One declared failed is not done: it may be a robot restarting (roslaunch's
        respawn), which must hear that the team finished rather than start the plan
        alone; the node lingers for it, no longer than its LINGER."""
        return all(m == self.robot or m in self.halted_peers for m in self.team)

    def waiting_for(self) -> Tuple[str, ...]:
        """Members whose READY the current barrier still lacks."""
        barrier = self.barrier
        if barrier is None or barrier.outcome is not None:
            return ()
        return tuple(m for m in barrier.members
                     if m not in barrier.readies and self._awaited(m, barrier))
