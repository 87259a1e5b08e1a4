"""Team-channel messages and the actions the core asks its shell to carry out.

These dataclasses are the pure core's view; `bite.ros.convert` maps them to and from the
ROS messages of msg/. Keeping them here means the engine, the knowledge base and the
simulation never depend on rospy.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Tuple

from bite.knowledge.facts import Fact

HEARTBEAT = "HEARTBEAT"   # liveness + the sender's running entries (engine)
READY = "READY"           # I am at this barrier; my candidates and condition facts (engine)
COMMIT = "COMMIT"         # this barrier completed with this basis (engine)
FACT = "FACT"             # fact versions for the listed recipients (knowledge base)
NACK = "NACK"             # I miss these sequences of yours (knowledge base)
DIGEST = "DIGEST"         # the last sequence I sent each recipient; say what you have
ACK = "ACK"               # the last sequence I have of each recipient, in order
ENGINE_KINDS = frozenset({HEARTBEAT, READY, COMMIT})
KNOWLEDGE_KINDS = frozenset({FACT, NACK, DIGEST, ACK})
ALL_KINDS = ENGINE_KINDS | KNOWLEDGE_KINDS


@dataclass(frozen=True)
class TeamMsg:
    """One team-channel message; fields are used per kind as msg/TeamMessage.msg says."""

    sender: str
    kind: str
    counter: int = 0
    barrier: str = ""
    team: Tuple[str, ...] = ()
    nodes: Tuple[str, ...] = ()
    phase: str = ""
    catchup: bool = False
    facts: Tuple[Fact, ...] = ()
    recipients: Tuple[str, ...] = ()
    seqs: Tuple[int, ...] = ()
    stack: Tuple[str, ...] = ()
    answers: Tuple[str, ...] = ()
    heard: Tuple[str, ...] = ()
    incarnation: int = 0
    incarnations: Tuple[int, ...] = ()
    stamp: float = 0.0
    tag: bytes = b""
    via: str = ""        # a copy sent on by this teammate (bite.engine.relay)


@dataclass(frozen=True)
class Entry:
    """A stack entry <node, team, params>, with an identity every teammate computes alike.

    The identity is what the entry's sub-team shares (the barrier that decided it, the
    node, the sorted team); params are this robot's own (docs/algorithm.md §3: ALLOCATE
    and VOTE answer for the robot whose service answers), so they never enter it."""

    ident: str
    node: str
    team: Tuple[str, ...]
    params: str = ""
    origin: str = ""     # the barrier whose decision pushed it ("" for the root)


@dataclass(frozen=True)
class Send:
    msg: TeamMsg


@dataclass(frozen=True)
class StartEntry:
    entry: Entry
    behavior: str


@dataclass(frozen=True)
class StopEntry:
    entry: Entry
    behavior: str
    reason: str


@dataclass(frozen=True)
class CallAllocate:
    request: int
    method: str
    nodes: Tuple[str, ...]
    team: Tuple[str, ...]


@dataclass(frozen=True)
class CallVote:
    request: int
    method: str
    nodes: Tuple[str, ...]
    team: Tuple[str, ...]


@dataclass(frozen=True)
class Inform:
    """Facts the engine learned from teammates at a barrier: hand them to the local KB."""

    facts: Tuple[Fact, ...]


@dataclass(frozen=True)
class EngineEvent:
    """START, STOP, DECISION, FAILURE, HALT and the team's repairs, as published on
    bite/events: `cause` (bite.team.causes) and `barrier` for programs, `detail` for people."""

    kind: str
    node: str = ""
    behavior: str = ""
    team: Tuple[str, ...] = ()
    params: str = ""
    entry: str = ""
    detail: str = ""
    cause: str = ""
    barrier: str = ""
    peer: str = ""          # a DISAGREEMENT's other side; node, team, params: own answer
    error: str = ""         # a crashed behaviour's exception, "Type: message"


@dataclass(frozen=True)
class Halt:
    """The plan is finished for this robot: `reason` in prose, `cause` from bite.team.causes."""

    ok: bool = True
    reason: str = ""
    cause: str = ""


@dataclass
class Counters:
    """Messages sent and received by kind, and dropped by cause."""

    sent: dict = field(default_factory=dict)
    received: dict = field(default_factory=dict)
    dropped: dict = field(default_factory=dict)

    def count(self, table: dict, key: str, n: int = 1) -> None:
        table[key] = table.get(key, 0) + n

    def plus(self, other: "Counters") -> "Counters":
        """Both counts added up (what a node publishes: its engine's and its channel's)."""
        total = Counters(dict(self.sent), dict(self.received), dict(self.dropped))
        for mine, theirs in ((total.sent, other.sent), (total.received, other.received),
                             (total.dropped, other.dropped)):
            for key, n in theirs.items():
                mine[key] = mine.get(key, 0) + n
        return total
