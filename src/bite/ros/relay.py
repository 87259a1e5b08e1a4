"""The main node passes its knowledge base what it needs from the team channel.

Only the main node of a robot subscribes to the team topic. Every team message is then
delivered to one subscriber per robot instead of two, which halves the team channel's
work: the knowledge base never reads the READYs and heartbeats it has no use for. What
it does need (bite.kbfeed), already checked and authenticated by the main node's channel,
goes to it on the robot's own `knowledge/team` topic.
"""
from __future__ import annotations

import threading
import time

from bite.msg import TeamMessage

from bite.kbfeed import KnowledgeFeed
from bite.messages import TeamMsg
from bite.ros.convert import team_to_ros
from bite.ros.outbox import Outbox

TOPIC = "knowledge/team"
STACK_TOPIC = "knowledge/stack"   # latched: bite/status, when the settled running entries changed


class KnowledgeRelay:
    def __init__(self, outbox: Outbox, robot: str, topic: str = TOPIC) -> None:
        self.publisher = outbox.publisher(topic, TeamMessage)
        self._lock = threading.Lock()
        self._feed = KnowledgeFeed(robot)

    def connected(self) -> bool:
        return self.publisher.get_num_connections() > 0

    def offer(self, msg: TeamMsg) -> None:
        """Pass `msg` on if the knowledge base needs it (any receiving thread)."""
        with self._lock:
            wanted = self._feed.wants(msg, time.monotonic())
        if wanted:
            self.publisher.publish(team_to_ros(msg))
