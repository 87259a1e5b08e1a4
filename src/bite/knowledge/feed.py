"""Which team messages a robot's knowledge base needs, picked by the node that reads them.

Only the main node of a robot reads the team topic (bite.ros.nodes.kb_handover passes the rest on).
Its knowledge base needs the fact messages (FACT, NACK, DIGEST, ACK) addressed to it
(one topic carries every robot's; a knowledge base ignores those that do not list it, and
learns each sender's incarnation from the digests a teammate is sent until it
acknowledges that start) and, from heartbeats,
each teammate's running entries, by which it routes facts and catches a teammate up on a
new entry. Those change only at transitions, so a heartbeat is passed on when its stack
differs from the last one passed on for that teammate, and otherwise once every
`refresh` seconds, so that a restarted knowledge base learns them again.
"""
from __future__ import annotations

from typing import Dict, Tuple

from bite.team.messages import HEARTBEAT, KNOWLEDGE_KINDS, TeamMsg


class KnowledgeFeed:
    def __init__(self, robot: str, refresh: float = 5.0) -> None:
        self.robot = robot
        self.refresh = refresh
        self._stacks: Dict[str, Tuple[Tuple[str, ...], float]] = {}

    def forget(self) -> None:
        """The knowledge base did not get what was passed on (its node was not connected
        yet): pass every teammate's next heartbeat on again."""
        self._stacks.clear()

    def wants(self, msg: TeamMsg, now: float) -> bool:
        """Whether the knowledge base should get `msg` (remembers what it was given)."""
        if msg.kind in KNOWLEDGE_KINDS:
            return self.robot in msg.recipients
        if msg.kind != HEARTBEAT:
            return False
        last = self._stacks.get(msg.sender)
        if last is not None and last[0] == msg.stack and now - last[1] < self.refresh:
            return False
        self._stacks[msg.sender] = (msg.stack, now)
        return True
