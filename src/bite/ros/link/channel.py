"""The team channel for one node: send, and take in only acceptable messages.

Over the team topic (transport `topic`) a message goes to every subscriber; over UDP
(transport `udp`, bite.ros.link.udp) it goes as datagrams to each teammate, and is still
published on the team topic, which then only recorders and monitors read."""
from __future__ import annotations

import io
import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Dict, Iterable, Optional, Set

import rospy
from bite.msg import TeamMessage

from bite.team.auth import Authenticator
from bite.team.datagrams import TooLarge
from bite.team.messages import KNOWLEDGE_KINDS, Counters, TeamMsg
from bite.team.roster import Address
from bite.ros.convert import team_from_ros, team_to_ros
from bite.ros.link.udp import AddressBook, DatagramLink
from bite.team.validate import refusal

if TYPE_CHECKING:
    from bite.ros.settings import RobotSettings


@dataclass(frozen=True)
class Datagrams:
    """The team channel over UDP: the port the main node listens on (0: any free one,
    announced on the master) and the roster of every robot's address, if there is one."""

    port: int = 0
    roster: Optional[Dict[str, Address]] = None


def datagrams(settings: "RobotSettings") -> Optional[Datagrams]:
    """The UDP set-up of a node's settings (None: the team topic)."""
    if settings.transport != "udp":
        return None
    return Datagrams(settings.udp_port, dict(settings.roster) if settings.roster else None)


class TeamChannel:
    """Both nodes of a robot open one to send; the main node's also receives, and hands
    the accepted messages to its handler."""

    def __init__(self, robot: str, team: Iterable[str], topic: str,
                 on_message: Optional[Callable[[TeamMsg], None]], counters: Counters,
                 auth: Optional[Authenticator] = None,
                 datagrams: Optional[Datagrams] = None) -> None:
        """`on_message` None: this node only sends (the knowledge base, which gets what
        it needs through its main node: see bite.ros.nodes.kb_handover). `datagrams`: over
        UDP, not the topic."""
        self.robot = robot
        self.team = frozenset(team)
        self.counters = counters
        self.auth = auth
        self._on_message = on_message
        self._logged: Set[str] = set()
        self._too_large: Set[str] = set()
        self._lock = threading.Lock()
        # rospy's own queued publisher, a thread per subscriber: one stalled teammate must
        # not hold up, nor cost, anyone's messages (bite.ros.link.writer is for local topics).
        self._pub = rospy.Publisher(topic, TeamMessage, queue_size=1000)
        self._link: Optional[DatagramLink] = None
        self._sub = None
        if datagrams is not None:
            book = AddressBook(robot, team, datagrams.roster)
            receiving = on_message is not None
            self._link = DatagramLink(book, datagrams.port,
                                      self._payload if receiving else None,
                                      lambda cause: self._refuse(cause, "?"))
            if receiving:
                book.announce(self._link.port)
                rospy.loginfo("bite: team channel over UDP, listening on port %d; teammates' "
                              "addresses from %s", self._link.port,
                              "the roster" if datagrams.roster else "the master")
            book.start()
        elif on_message is not None:
            self._sub = rospy.Subscriber(topic, TeamMessage, self._receive, queue_size=1000,
                                         tcp_nodelay=True)

    @property
    def subscriber(self) -> Optional[rospy.Subscriber]:
        """The team topic's subscriber (None when this node only sends, or over UDP)."""
        return self._sub

    @property
    def link(self) -> Optional[DatagramLink]:
        """The UDP socket (None over the topic)."""
        return self._link

    def connected(self) -> int:
        return self._pub.get_num_connections()

    def send(self, msg: TeamMsg) -> None:
        if self.auth is not None:
            msg = self.auth.sign(msg)
        ros_msg = team_to_ros(msg)
        self._pub.publish(ros_msg)   # over UDP: for recorders (rospy skips it with none)
        if self._link is None:
            return
        buffer = io.BytesIO()
        ros_msg.serialize(buffer)
        # a knowledge message is read only by its recipients; the rest by every teammate
        to = msg.recipients if msg.kind in KNOWLEDGE_KINDS else \
            sorted(m for m in self.team if m != self.robot)
        try:
            self._link.send(buffer.getvalue(), to)
        except TooLarge as error:
            keys = ", ".join(sorted({f.key for f in msg.facts})) or "none"
            self._refuse("too_large", self.robot)
            with self._lock:
                first = keys not in self._too_large
                self._too_large.add(keys)
            if first:   # the knowledge channel sends it again: say it once per facts
                rospy.logerr("bite: a %s message (facts: %s) was not sent: %s; keep fact "
                             "values shorter", msg.kind, keys, error)

    def _payload(self, payload: bytes) -> None:
        """A whole datagram message (the UDP thread)."""
        ros_msg = TeamMessage()
        try:
            ros_msg.deserialize(payload)
        except Exception:  # noqa: BLE001 - any undecodable message is counted, not fatal
            self._refuse("malformed", "?")
            return
        self._receive(ros_msg)

    def close(self) -> None:
        if self._link is not None:
            self._link.close()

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
