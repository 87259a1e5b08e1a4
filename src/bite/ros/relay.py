"""What the main node passes on to its knowledge base from the team channel.

Only the main node of a robot subscribes to the team topic. Every team message is then
delivered to one subscriber per robot instead of two, which halves the team channel's
work: the knowledge base never reads the READYs and heartbeats it has no use for. The
main node hands it, over the robot's own `knowledge/team` topic, the messages that are
for it (FACT, NACK, DIGEST, already checked and authenticated by the main node's channel)
and a teammate's heartbeat when that teammate's running entries changed (the knowledge
base routes facts by them), plus one every REFRESH seconds per teammate so a restarted
knowledge base learns them again.
"""
from __future__ import annotations

import threading
import time
from typing import Dict, Tuple

import rospy
from bite.msg import TeamMessage

from bite.messages import HEARTBEAT, KNOWLEDGE_KINDS, TeamMsg
from bite.ros.convert import team_to_ros

TOPIC = "knowledge/team"
REFRESH = 5.0


class KnowledgeRelay:
    def __init__(self) -> None:
        self.publisher = rospy.Publisher(TOPIC, TeamMessage, queue_size=10000,
                                         tcp_nodelay=True)
        self._lock = threading.Lock()
        self._stacks: Dict[str, Tuple[Tuple[str, ...], float]] = {}

    def connected(self) -> bool:
        return self.publisher.get_num_connections() > 0

    def offer(self, msg: TeamMsg) -> None:
        """Pass `msg` on if the knowledge base needs it (any receiving thread)."""
        if msg.kind == HEARTBEAT:
            now = time.monotonic()
            with self._lock:
                last = self._stacks.get(msg.sender)
                if last is not None and last[0] == msg.stack and now - last[1] < REFRESH:
                    return
                self._stacks[msg.sender] = (msg.stack, now)
        elif msg.kind not in KNOWLEDGE_KINDS:
            return
        self.publisher.publish(team_to_ros(msg))
