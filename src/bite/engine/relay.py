"""Sending on what a teammate does not hear: the Relay.

Each robot's messages reach each teammate over a link of their own (rospy: one TCP
connection per publisher and subscriber; over datagrams, each pair's own losses), and
across a lossy link one pair may not hear each other for a long time while each hears a
third robot that hears both (a TCP connection stalls on its own, for seconds, and at a
30 % loss each way for minutes; bench/PROFILE.md has the runs that showed it). Vouching (bite.engine.liveness) keeps such a
teammate from being declared failed, but a barrier still waits for its READY, which does
not come: the team stood still, or went on in parts. The team as a whole stays
connected, so a robot that hears a READY or a COMMIT sends a copy on (`via` itself) when
a teammate's heartbeat says it does not hear the sender but hears this robot.

A copy is sent on once per message (a READY is a snapshot: its retransmissions are the
same message), and copies are not sent on again: one hop, so they cannot circle. At its
receiver a copy counts as the sender's message at barriers (a READY, a COMMIT) and as a
vouch for the sender, not as hearing it: its heartbeat still says it does not hear the
sender, so copies go on while they are needed and stop once the direct connection is
back. Heartbeats are not sent on: readmission needs the teammate heard itself. On a
link where everyone hears everyone (heartbeats name nobody) nothing is sent on.
"""
from __future__ import annotations

from collections import OrderedDict
from dataclasses import replace
from typing import Optional, Tuple

from bite.engine.barrierbook import remember
from bite.engine.peers import Peers
from bite.team.messages import COMMIT, READY, TeamMsg

KINDS_SENT_ON = (READY, COMMIT)


class Relay:
    """Which messages this robot sends on, which it sent on already, and which copies
    of READYs are older than one it has (overtaken by their sender's next READY)."""

    def __init__(self, robot: str, peers: Peers, remember: int, fresh: float) -> None:
        self.robot = robot
        self.peers = peers
        self.fresh = fresh
        self._remember = remember
        self._sent: "OrderedDict[Tuple[object, ...], None]" = OrderedDict()
        self._newest: "OrderedDict[Tuple[str, str], Tuple[int, int]]" = OrderedDict()

    def stale(self, msg: TeamMsg) -> bool:
        """Whether `msg`, a copy of a READY, is older than one its sender sent for the
        same barrier that this robot has read (by incarnation and counter). A sender's
        own messages arrive in order, but a copy sent on and the direct one race: the
        older must not undo what the newer said (whom the sender counts, at a merge that
        widened). Direct READYs are always read: their order is their connection's."""
        if msg.kind != READY:
            return False
        key, order = (msg.sender, msg.barrier), (msg.incarnation, msg.counter)
        newest = self._newest.get(key)
        if newest is not None and order < newest and msg.via:
            return True
        remember(self._newest, key, order, self._remember)
        return False

    def copy_of(self, msg: TeamMsg, now: float) -> Optional[TeamMsg]:
        """The copy of `msg` to send on, or None (not needed, sent on already, or old:
        sent more than `fresh` seconds ago, by its stamp)."""
        if msg.kind not in KINDS_SENT_ON or msg.via or msg.sender == self.robot or \
                now - msg.stamp > self.fresh or not self.peers.missed(msg.sender):
            return None
        key = (msg.sender, msg.incarnation, msg.kind, msg.barrier, msg.team, msg.nodes)
        if key in self._sent:
            return None
        remember(self._sent, key, None, self._remember)
        return replace(msg, via=self.robot)
