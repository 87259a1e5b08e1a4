"""The two ends of `bite.ros.link.reregister`'s count of masters, as processes of their own
for test_reregister: `main` is a robot's main node as far as its `bite/masters` count
goes (it publishes 1, and each number it reads on stdin), `follower` is one of the
robot's other processes (it follows that count, and prints what it registered again)."""
import sys

import bite.ros  # noqa: F401  (bite's lean imports, as every BITE process)
import rospy
from std_msgs.msg import UInt32

from bite.ros.link.reregister import FIRST_MASTER, MASTERS_TOPIC, follow_main_node


def main() -> None:
    rospy.init_node("bite", disable_signals=True)
    pub = rospy.Publisher(MASTERS_TOPIC, UInt32, queue_size=None, latch=True)
    pub.publish(UInt32(data=FIRST_MASTER))
    print("ready", flush=True)
    for line in sys.stdin:
        pub.publish(UInt32(data=int(line)))
        print("published", line.strip(), flush=True)


def follower() -> None:
    rospy.init_node("follower", disable_signals=True)
    follow_main_node("robot1", lambda count: print("registered", count, flush=True))
    # the same topic's callbacks run in the order they were added: once this one says a
    # count, the follower has taken it
    rospy.Subscriber(MASTERS_TOPIC, UInt32, lambda m: print("heard", m.data, flush=True))
    print("ready", flush=True)
    rospy.spin()


if __name__ == "__main__":
    {"main": main, "follower": follower}[sys.argv[1]]()
