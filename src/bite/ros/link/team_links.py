"""The team topic's connections a main node lacks: asked of the master, and made.

rospy connects a subscriber to a topic's publisher when the master tells it the
publisher is there (its publisherUpdate call), and never by itself after. Two ways a
teammate's connection goes missing for good:

- the master's publisherUpdate to this node failed: roscore's own sockets are not
  bite's (bite.ros.link.sockets), and across a lossy link its one call for a publisher that
  registered later can fail; it does not call again;
- a connection closed (its publisher ended it, or the stream broke): rospy's receiving
  loop ends, and connects again only after an error it saw on the way in; and a
  connection that failed to be made, when the publisher's node then did not answer
  rospy's question whether it still publishes (across the same lossy link), is given
  up and left in the subscriber's list, where it stands for the publisher for good.

Either way the teammate is never heard again: held failed, and the team finishes as two
halves (bench/netns_lossy.py at 30 % loss each way, one run in five). So while the
engine holds a teammate failed, or since a connection on the team topic closed, the
main node asks the master for the topic's publishers (its own registerSubscriber, which
answers with them) and, for those it still lacks SETTLE seconds later, hands the list
to its own publisherUpdate, where rospy connects to each it has no connection to. The
questions wait as bite.team.asklater says (the first after FIRST_ASK seconds of the want,
doubling up to MOST_ASK): with one robot of 32 gone for good, the 31 others ask the
master about once a second between them.
"""
from __future__ import annotations

import threading
import time
import xmlrpc.client
from typing import Any, Callable, List, Optional

import rospy
from rospy.impl.registration import get_topic_manager

from bite.team.asklater import AskLater
from bite.ros.link.master_watch import master_proxy

FIRST_ASK = 2.0
MOST_ASK = 30.0
# A publisher the master lists and this node lacks may be one rospy is connecting to
# already (its question to the publisher's node is not yet answered, across a lossy link
# that takes seconds): looked at again after this long before it is handed over, or
# rospy makes a second connection and drops one (seen at 40 % loss: both robots of host
# a "mended" a publisher 1.4 s after the master's call, while rospy was connecting).
SETTLE = 2.0


def live_connections(impl: Any) -> int:
    """A subscriber's connections, but those rospy gave up (`done`, and still listed)."""
    return sum(1 for connection in list(impl.connections)
               if not getattr(connection, "done", False))


def connect_missing(topic: str, data_type: str, settle: float = SETTLE,
                    wait: Callable[[float], None] = time.sleep) -> List[str]:
    """Ask the master for `topic`'s publishers and have this node connect to those it
    has no live connection to, `settle` seconds later still (a given-up one is removed
    first: rospy would take it for a connection); the URIs it had none to."""
    caller, uri = rospy.get_name(), rospy.get_node_uri()
    code, _message, publishers = master_proxy().registerSubscriber(caller, topic,
                                                                   data_type, uri)
    impl = get_topic_manager().get_subscriber_impl(topic)
    if code != 1 or impl is None:
        return []

    def lacking() -> List[str]:
        for connection in list(impl.connections):
            if getattr(connection, "done", False):
                impl.remove_connection(connection)
        return [publisher for publisher in publishers if not impl.has_connection(publisher)]
    missing = lacking()
    if missing:
        wait(settle)
        missing = lacking()
    if missing:
        # the node's own slave API: rospy makes each connection in a thread of its own
        xmlrpc.client.ServerProxy(uri).publisherUpdate(caller, topic, publishers)
    return missing


class TeamLinks:
    """Watches one subscriber's connections (`look`, from the node's loop) and asks the
    master, in a thread of its own, when they are to be mended."""

    def __init__(self, subscriber: rospy.Subscriber,
                 on_mended: Callable[[List[str]], None] = lambda missing: None,
                 schedule: Optional[AskLater] = None) -> None:
        self._sub = subscriber
        self._on_mended = on_mended
        self._schedule = schedule or AskLater(FIRST_ASK, MOST_ASK)
        self._seen = 0              # connections at the last look
        self._closed = False        # one closed since the last question
        self._asking = threading.Lock()   # held while a question waits for the master

    def look(self, now: float, holds_failed: bool) -> None:
        """Cheap (no call): count the connections; start a question when one is due."""
        count = live_connections(self._sub.impl)
        self._closed = self._closed or count < self._seen
        self._seen = count
        if not self._schedule.due(now, holds_failed or self._closed):
            return
        if not self._asking.acquire(blocking=False):
            return                  # the question before still waits for the master
        self._closed = False
        threading.Thread(target=self._ask, name="team-links", daemon=True).start()

    def _ask(self) -> None:
        try:
            missing = connect_missing(self._sub.resolved_name, self._sub.type)
        except (OSError, xmlrpc.client.Error, ValueError):
            missing = []            # no master now: bite.ros.link.master_watch says so
        finally:
            self._asking.release()
        if missing:
            self._on_mended(missing)
