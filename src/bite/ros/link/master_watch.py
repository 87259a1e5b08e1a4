"""Is the ROS master there? A robot's main node asks once a second and says when not.

In ROS 1 the master is the one piece every robot shares: connections already made
between nodes work without it, new ones (a behaviour process that starts, a service
looked up for the first time) cannot be made. The watch posts ("master", up, when) to the
node's queue at every change, and when a master answers that does not know this node (a
new one on the same URI), so the node can say so (MASTER_LOST, MASTER_BACK), hold the
behaviour starts that would hang, register again, and halt the robot if the master stays
away.
The question has a timeout of its own: a master whose machine vanished must not hang it.
"""
from __future__ import annotations

import socket
import threading
import time
import urllib.parse
import xmlrpc.client
from typing import Callable, Optional, Tuple

import rosgraph

PERIOD = 1.0       # seconds between two questions, no more often
TIMEOUT = 2.0      # how long one question may take
LOST_AFTER = 3     # questions in a row unanswered, its port refusing: the master is gone
BUSY_LOST_AFTER = 20   # unanswered, its port not refusing: frozen or away, not just busy


class _Transport(xmlrpc.client.Transport):
    def make_connection(self, host):  # type: ignore[no-untyped-def]
        connection = super().make_connection(host)
        connection.timeout = TIMEOUT
        return connection


def master_proxy() -> xmlrpc.client.ServerProxy:
    """The master's API, with questions that give up after TIMEOUT."""
    return xmlrpc.client.ServerProxy(rosgraph.get_master_uri(), transport=_Transport())


def knows_node(caller_id: str) -> Optional[bool]:
    """Whether the master that answers is one `caller_id` registered with (a master
    restarted on the same URI knows nothing of what was registered before); None when
    no master answers."""
    try:
        code, _message, _uri = master_proxy().lookupNode(caller_id, caller_id)
    except (OSError, xmlrpc.client.Error, ValueError):
        return None
    return code == 1


def master_refuses() -> bool:
    """Whether the master's host says that nothing listens on its port (the master
    process is gone). A connection that times out says nothing: the master's listen
    queue is 5 long, and a master busy with the start of 32 robots lets the kernel drop
    the connections past it, as a host that went away would."""
    return _connect() is False


def _connect() -> Optional[bool]:
    """True: the master's port took a connection; False: refused (or no such host);
    None: no answer in time."""
    uri = urllib.parse.urlsplit(rosgraph.get_master_uri())
    try:
        with socket.create_connection((uri.hostname or "localhost", uri.port or 11311),
                                      timeout=TIMEOUT):
            return True
    except (socket.timeout, TimeoutError):
        return None
    except (OSError, ValueError):
        return False


def publishers_answer(topic: str, caller_id: str) -> Optional[bool]:
    """Whether a node that publishes `topic` (as the master says) answers on its own
    API: a node killed without a word stays registered, but does not answer. True when
    one answers; False when none can (no publisher, or its host refuses the connection:
    the process is gone); None when the question got no answer in time (a lossy or cut
    link, a host away), which says nothing of the node."""
    try:
        _code, _message, state = master_proxy().getSystemState(caller_id)
        nodes = next((n for t, n in state[0] if t == topic), [])
    except (OSError, xmlrpc.client.Error, ValueError, TypeError, IndexError):
        return None
    verdict: Optional[bool] = False
    for node in nodes:
        try:
            _code, _message, uri = master_proxy().lookupNode(caller_id, node)
            proxy = xmlrpc.client.ServerProxy(uri, transport=_Transport())
            if proxy.getPid(caller_id)[0] == 1:
                return True
        except ConnectionRefusedError:
            continue
        except (OSError, xmlrpc.client.Error, ValueError, TypeError, IndexError):
            verdict = None
    return verdict


class MasterWatch:
    def __init__(self, caller_id: str, post: Callable[[Tuple], None]) -> None:
        self.uri = rosgraph.get_master_uri()
        self.up = True
        self._caller_id = caller_id
        self._post = post
        self._stop = threading.Event()
        threading.Thread(target=self._loop, name="master-watch", daemon=True).start()

    def knows_us(self) -> bool:
        """Whether the master that answers is the one this node registered with."""
        return knows_node(self._caller_id) is True

    def _loop(self) -> None:
        """One question a second (lookupNode of this node): no answer, a master that
        knows us, or one that does not (restarted, perhaps within LOST_AFTER).

        A master that misses its answers while its port does not refuse connections is
        busy (the start of 32 robots on two cores keeps it so for tens of seconds), not
        lost: the connections made go on working, and halting the team for it would be
        wrong. Only one silent for BUSY_LOST_AFTER questions is lost then (a frozen
        process, or a host that went away)."""
        unanswered = 0
        while not self._stop.wait(PERIOD):
            known = knows_node(self._caller_id)
            unanswered = unanswered + 1 if known is None else 0
            up = not self._silent(unanswered) if self.up else unanswered == 0
            if up != self.up:
                self.up = up
                self._post(("master", up, time.time()))
            elif up and known is False:
                self._post(("master", True, time.time()))   # a new one: register again

    @staticmethod
    def _silent(unanswered: int) -> bool:
        """Whether `unanswered` questions in a row make the master lost."""
        if unanswered < LOST_AFTER:
            return False
        return unanswered >= BUSY_LOST_AFTER or master_refuses()

    def stop(self) -> None:
        self._stop.set()
