"""The global team topic for one node: publish, and take in only acceptable messages."""
from __future__ import annotations

import threading
from typing import Callable, Iterable, Optional, Set

import rospy
from bite.msg import TeamMessage

from bite.team.auth import Authenticator
from bite.team.messages import KNOWLEDGE_KINDS, Counters, TeamMsg
from bite.ros.convert import team_from_ros, team_to_ros
from bite.team.validate import refusal


class TeamChannel:
    """Both nodes of a robot open one to send; the main node's also receives, and hands
    the accepted messages to its handler."""

    def __init__(self, robot: str, team: Iterable[str], topic: str,
                 on_message: Optional[Callable[[TeamMsg], None]], counters: Counters,
                 auth: Optional[Authenticator] = None) -> None:
        """`on_message` None: this node only sends (the knowledge base, which gets what
        it needs through its main node: see bite.ros.nodes.relay)."""
        self.robot = robot
        self.team = frozenset(team)
        self.counters = counters
        self.auth = auth
        self._on_message = on_message
        self._logged: Set[str] = set()
        self._lock = threading.Lock()
        # rospy's own queued publisher, a thread per subscriber: one stalled teammate must
        # not hold up, nor cost, anyone's messages (bite.ros.link.outbox is for local topics).
        self._pub = rospy.Publisher(topic, TeamMessage, queue_size=1000)
        self._sub = None if on_message is None else rospy.Subscriber(
            topic, TeamMessage, self._receive, queue_size=1000, tcp_nodelay=True)

    @property
    def subscriber(self) -> Optional[rospy.Subscriber]:
        """The team topic's subscriber (None when this node only sends)."""
        return self._sub

    def connected(self) -> int:
        return self._pub.get_num_connections()

    def send(self, msg: TeamMsg) -> None:
        if self.auth is not None:
            msg = self.auth.sign(msg)
        self._pub.publish(team_to_ros(msg))

    def _receive(self, ros_msg: TeamMessage) -> None:
        if ros_msg.sender == self.robot:
            return                  # its own, which rospy hands back to the sending node
        if ros_msg.kind in KNOWLEDGE_KINDS and self.robot not in ros_msg.recipients:
            # another robot's knowledge: neither this node nor its knowledge base reads
            # it, and at 32 robots most of the topic is that (every knowledge base's
            # ACKs and DIGESTs), so it is left before it is converted and checked
            return
        try:
            msg = team_from_ros(ros_msg)
        except Exception:  # noqa: BLE001 - any undecodable message is counted, not fatal
            self._refuse("malformed", "?")
            return
        cause = refusal(msg, self.team)
        if cause is None and self.auth is not None:
            with self._lock:
                cause = self.auth.check(msg)
        if cause is not None:
            self._refuse(cause, msg.sender)
            return
        assert self._on_message is not None
        try:
            self._on_message(msg)
        except Exception as error:  # noqa: BLE001 - a bad message must never kill a robot
            self._refuse("handler_error", msg.sender)
            rospy.logerr("bite: a %s message from %s could not be handled: %r", msg.kind,
                         msg.sender, error)

    def counted(self) -> Counters:
        """A copy of what this channel counted, taken under its lock (rospy's receiving
        threads count while the node's thread reads)."""
        with self._lock:
            return Counters(dict(self.counters.sent), dict(self.counters.received),
                            dict(self.counters.dropped))

    def _refuse(self, cause: str, sender: str) -> None:
        with self._lock:
            self.counters.count(self.counters.dropped, cause)
            first = cause not in self._logged
            self._logged.add(cause)
        if first:
            rospy.logwarn("bite: ignoring team messages (%s), first from '%s'; further "
                          "ones are only counted on bite/counters", cause, sender)
