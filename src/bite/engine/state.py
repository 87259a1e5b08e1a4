"""One robot's engine state, as one value: the RobotState.

As raft keeps one struct per node, everything of one robot's BITE that changes in a run
is a field of this one record: the phase and the clock, the stack and its behaviours
(PlanStack), what is known of each teammate (Peers: one Teammate record each, and their
liveness), the open barrier and the book of barriers (Rendezvous), the answers decided
(AnswerBook), the merge generations and repairs (Healer), the heartbeat schedule
(Heartbeats), the copies relayed (Relay), the condition facts believed (KnowledgeStore)
and the actions collected for the shell (Outbox). Each of those parts owns its piece and
is changed only through its own methods; the rules (bite.engine.transitions,
bite.engine.teaminput) are the functions that read the state and call them. The
phase, the clock and the request numbers change only here.

The state is a value: two states compare equal when their snapshots are equal
(bite.engine.snapshot: everything that can change, written as plain data), it prints as
that snapshot, and `digest` names it in 16 hex digits, which is what `bite_explore` uses to
tell states it has seen. What is fixed for a run (the plan, the configuration) is not in
it: the Engine holds those beside it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Optional, Tuple

from bite.engine.answerbook import AnswerBook
from bite.engine.config import IDLE, JOINING, EngineConfig
from bite.engine.healer import Healer
from bite.engine.heartbeats import Heartbeats
from bite.engine.outbox import Outbox
from bite.engine.peers import Peers
from bite.engine.planstack import PlanStack
from bite.engine.relay import Relay
from bite.engine.rendezvous import Rendezvous
from bite.engine.snapshot import digest, pretty, snapshot
from bite.knowledge.facts import FusePolicy, KnowledgeStore
from bite.plan.model import Plan


@dataclass(eq=False)
class RobotState:
    """Everything of one robot's engine that changes in a run."""

    robot: str
    team: Tuple[str, ...]
    incarnation: int
    facts: KnowledgeStore
    out: Outbox
    stack: PlanStack
    peers: Peers
    rendezvous: Rendezvous
    answers: AnswerBook
    healer: Healer
    beats: Heartbeats
    relay: Relay
    phase: str = IDLE
    now: float = 0.0
    join_by: float = 0.0     # rejoining: when it starts at the root if nobody took it back
    requests: int = 0        # the last method call's number

    @classmethod
    def initial(cls, robot: str, team: Iterable[str], plan: Plan, config: EngineConfig,
                policy: Optional[FusePolicy] = None, incarnation: int = 1) -> "RobotState":
        """The state of a robot whose node just started: idle, at time 0, nothing heard."""
        members = tuple(sorted(set(team)))
        if robot not in members:
            raise ValueError(f"robot '{robot}' is not in the team {list(members)}")
        out = Outbox(plan, incarnation)
        stack = PlanStack(plan, out)
        peers = Peers(robot, members, config.failure_timeout, config.heartbeat_period)
        rendezvous = Rendezvous(robot, config, peers)
        answers = AnswerBook(robot, config.remember_barriers)
        return cls(robot, members, incarnation, KnowledgeStore(policy), out, stack, peers,
                   rendezvous, answers,
                   Healer(robot, config, stack, peers, rendezvous, answers),
                   Heartbeats(robot, members, config, out, stack, peers, rendezvous,
                              answers),
                   Relay(robot, peers, config.remember_barriers, config.failure_timeout))

    # ----------------------------------------------- what changes only here
    def at(self, now: float) -> None:
        """The clock reads `now`: the steps from here are taken at that time."""
        self.now = now

    def enter(self, phase: str) -> None:
        """The robot moves to `phase` (bite.engine.config: IDLE, JOINING, EXPANDING,
        MONITORING, VOTING, HALTED)."""
        self.phase = phase

    def join_until(self, deadline: float) -> None:
        """Rejoining: it listens until `deadline`, then starts at the root."""
        self.phase = JOINING
        self.join_by = deadline

    def next_request(self) -> int:
        """A new number for a method call, so a late answer to an older call is known."""
        self.requests += 1
        return self.requests

    # ----------------------------------------------- the state as a value
    def snapshot(self) -> tuple:
        return snapshot(self)

    def digest(self) -> str:
        return digest(self)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RobotState):
            return NotImplemented
        return self.snapshot() == other.snapshot()

    __hash__ = None  # type: ignore[assignment]  # it changes: never a key

    def __str__(self) -> str:
        return pretty(self.snapshot())

