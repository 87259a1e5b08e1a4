"""One sending thread per node, writing its local publications straight to the sockets.

A rospy publisher made with a queue_size gives each subscriber connection a thread of
its own: one publish wakes as many threads as there are subscribers (1.1 ms of CPU per
message to 8 subscribers, against 0.3 ms written from one thread, measured with rospy
1.15 on this project's 2-core machine). For the robot's own topics (events, status, the
knowledge base's feeds, the launchers' control topics) each node has one thread that
takes publications in order from a queue and publishes them on publishers made without
a queue (rospy then writes to each connection in the calling thread). The engine's
thread never waits for a socket.

A subscriber that stops reading would make such a write block once its socket buffer is
full, and with it every publication of the node. So every connection gets a send
timeout: a write that cannot finish within it fails, rospy closes that one connection,
and its subscriber connects again. That is why the team topic is not sent from here
(bite.ros.link.channel): with 32 robots on 2 cores, overloaded teammates lost connections
that way, heard nothing more from some robots and declared them failed.
"""
from __future__ import annotations

import functools
import queue
import threading
import time
import warnings
from typing import Any, Callable

import rospy

from bite.ros.link import sockets
from bite.ros.link.sockets import ConnectionTuner

SEND_TIMEOUT = 1.0   # seconds a write to one subscriber may block before it is dropped

# rospy warns about every publisher made without a queue, as if by mistake; here it is
# the point (and the warning would tell users to change what they cannot).
warnings.filterwarnings("ignore", message="The publisher should be created with an "
                        "explicit keyword argument 'queue_size'", category=SyntaxWarning)


class Writer:
    """The node's sending thread; `publisher()` makes the publishers that use it."""

    def __init__(self, send_timeout: float = SEND_TIMEOUT) -> None:
        self._tuner = ConnectionTuner(sockets.send_timeout(send_timeout))
        self._queue: "queue.Queue[Callable[[], None]]" = queue.Queue()
        self._thread = threading.Thread(target=self._run, name="bite-writer", daemon=True)
        self._thread.start()

    def publisher(self, topic: str, msg_type: type, latch: bool = False) -> "Publication":
        return Publication(self, rospy.Publisher(topic, msg_type, queue_size=None,
                                                 latch=latch))

    def put(self, publisher: rospy.Publisher, msg: Any) -> None:
        self._queue.put(functools.partial(self._send, publisher, msg))

    def unregister(self, publication: "Publication") -> None:
        """Unregister a publisher after what was put for it so far (that costs a call to
        the master, which the engine's thread need not wait for either)."""
        self.call(publication.publisher.unregister)

    def call(self, work: Callable[[], None]) -> None:
        """Run `work` in the sending thread, after everything put before it."""
        self._queue.put(work)

    def flush(self, timeout: float) -> bool:
        """Wait until everything put so far was written (at a node's end: the last
        counters and the halt must still go out). False if that took over `timeout`."""
        deadline = time.monotonic() + timeout
        with self._queue.all_tasks_done:
            while self._queue.unfinished_tasks:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._queue.all_tasks_done.wait(left)
        return True

    def _run(self) -> None:
        while True:
            work = self._queue.get()
            try:
                work()
            except Exception as error:  # noqa: BLE001 - one failure must not end sending
                rospy.logerr("bite: writer: %r", error)
            finally:
                self._queue.task_done()

    def _send(self, publisher: rospy.Publisher, msg: Any) -> None:
        self._tuner.tune(publisher)   # (rospy leaves its sockets blocking for good)
        try:
            publisher.publish(msg)
        except rospy.ROSException:
            pass    # the topic closed: the node is shutting down
        except Exception as error:  # noqa: BLE001 - one bad message must not end sending
            rospy.logerr("bite: could not publish on %s: %r", publisher.resolved_name,
                         error)


class Publication:
    """A publisher whose publish() only queues the message for the node's Writer."""

    def __init__(self, writer: Writer, publisher: rospy.Publisher) -> None:
        self._writer = writer
        self.publisher = publisher

    def publish(self, msg: Any) -> None:
        self._writer.put(self.publisher, msg)

    def get_num_connections(self) -> int:
        return self.publisher.get_num_connections()
