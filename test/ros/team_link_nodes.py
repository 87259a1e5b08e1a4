"""The two ends of a team-topic connection, as processes of their own for test_team_links.

`talker` publishes a count on TOPIC ten times a second and, for each "drop" line on its
stdin, closes every connection its publisher has (as a publisher that ended a broken
stream does) and says the count it had then. `listener [--mend] [--give-up]` subscribes,
prints "heard" for the first message after each silence and every tenth count, and loses every publisherUpdate call from the master, as a
node across a lossy link can: it learns only of the publishers there when it
subscribed. `--give-up`: its first try to connect to a publisher fails and the question
whether the publisher still publishes gets no answer, as across a lossy link, so rospy
gives the connection up (and keeps it listed). With `--mend` it runs bite.ros.link.team_links.TeamLinks, wanting while nothing was heard for a
second (as a main node wants while its engine holds a teammate failed).
"""
import sys
import threading
import time

import bite.ros  # noqa: F401  (bite's lean imports, as every BITE process)
import rospy
from rospy.exceptions import TransportInitError
from rospy.impl import masterslave, tcpros_base, tcpros_pubsub
from std_msgs.msg import UInt32

from bite.team.asklater import AskLater
from bite.ros.link.team_links import TeamLinks

TOPIC = "/team_links_test"
SILENCE = 1.0


def talker() -> None:
    rospy.init_node("talker", disable_signals=True)
    pub = rospy.Publisher(TOPIC, UInt32, queue_size=10)
    count = [0]

    def drops() -> None:
        for line in sys.stdin:
            if line.strip() == "drop":
                for connection in list(pub.impl.connections):
                    connection.close()
                print(f"dropped at {count[0]}", flush=True)
    threading.Thread(target=drops, daemon=True).start()
    print("ready", flush=True)
    while not rospy.is_shutdown():
        pub.publish(UInt32(data=count[0]))
        count[0] += 1
        time.sleep(0.1)        # a talker's rate, not a synchronisation


def lose_the_first_connection() -> None:
    """rospy's subscriber gives its connection up, as across a lossy link it can."""
    connect = tcpros_base.TCPROSTransport.connect
    tries = []

    def failing_once(self, *args, **kwargs):
        tries.append(1)
        if len(tries) == 1:
            raise TransportInitError("the header did not arrive (the test's)")
        return connect(self, *args, **kwargs)
    tcpros_base.TCPROSTransport.connect = failing_once
    tcpros_pubsub.check_if_still_publisher = lambda topic, uri: False


def listener(mend: bool, give_up: bool) -> None:
    if give_up:
        lose_the_first_connection()
    update = masterslave.ROSHandler.publisherUpdate

    def lossy_update(self, caller_id, topic, publishers):
        if caller_id == "/master":
            print("lost an update from the master", flush=True)
            return 1, "", 0
        return update(self, caller_id, topic, publishers)
    masterslave.ROSHandler.publisherUpdate = lossy_update
    rospy.init_node("listener", disable_signals=True)
    heard = [0.0]

    def on_count(msg: UInt32) -> None:
        if time.monotonic() - heard[0] > SILENCE:
            print("heard", flush=True)
        if msg.data % 10 == 0:
            print(f"got {msg.data}", flush=True)
        heard[0] = time.monotonic()
    sub = rospy.Subscriber(TOPIC, UInt32, on_count, queue_size=100)
    links = TeamLinks(sub, lambda missing: print("mended", len(missing), flush=True),
                      AskLater(0.5, 2.0)) if mend else None
    print("ready", flush=True)
    while not rospy.is_shutdown():
        if links is not None:
            links.look(time.monotonic(), time.monotonic() - heard[0] > SILENCE)
        time.sleep(0.1)        # the node's loop period, as BITE.py's looks at most each 0.5 s


if __name__ == "__main__":
    if sys.argv[1] == "talker":
        talker()
    else:
        listener("--mend" in sys.argv[2:], "--give-up" in sys.argv[2:])
