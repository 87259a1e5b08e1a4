"""The main node passes its knowledge base what it needs from the team channel.

Only the main node of a robot subscribes to the team topic. Every team message is then
delivered to one subscriber per robot instead of two, which halves the team channel's
work: the knowledge base never reads the READYs and heartbeats it has no use for. What
it does need (bite.knowledge.feed), already checked and authenticated by the main node's channel,
goes to it on the robot's own `knowledge/team` topic, or, when the knowledge base lives
in the main node's process (`~serve_knowledge`), by a call.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional

from bite.msg import TeamMessage

from bite.knowledge.feed import KnowledgeFeed
from bite.team.messages import TeamMsg
from bite.ros.convert import team_to_ros
from bite.ros.link.writer import Writer

TOPIC = "knowledge/team"
STACK_TOPIC = "knowledge/stack"   # latched: bite/status, when the settled running entries changed


class KnowledgeHandover:
    def __init__(self, writer: Writer, robot: str, topic: str = TOPIC,
                 local: Optional[Callable[[TeamMsg], None]] = None) -> None:
        """`local`: the knowledge base's own intake, in this process (no topic)."""
        self._local = local
        self.publisher = None if local is not None else writer.publisher(topic, TeamMessage)
        self._lock = threading.Lock()
        self._feed = KnowledgeFeed(robot)

    def connected(self) -> bool:
        return self.publisher is None or self.publisher.get_num_connections() > 0

    def offer(self, msg: TeamMsg) -> None:
        """Pass `msg` on if the knowledge base needs it (any receiving thread). Until
        KnowledgeBase.py's node has connected, nothing published reaches it: the feed
        must not count a teammate's stack as passed on, or the knowledge base would not
        hear of it until its next change or refresh (a robot whose first fact then went
        to nobody: legacy_3 over udp, where teammates' heartbeats arrive before the
        robot's own nodes have connected). A fact message lost so is asked for again."""
        with self._lock:
            if self.publisher is not None and self.publisher.get_num_connections() == 0:
                self._feed.forget()
                return
            wanted = self._feed.wants(msg, time.monotonic())
        if not wanted:
            return
        if self._local is not None:
            self._local(msg)
        else:
            self.publisher.publish(team_to_ros(msg))
