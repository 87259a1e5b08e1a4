"""A peer process for test_writer.py: `pub COUNT SIZE` sends through an Writer, `sub`
prints what it got (only the last message, to keep the pipe quiet)."""
import sys
import time

import rospy
from std_msgs.msg import String

TOPIC = "/writer_test"


def subscriber() -> int:
    rospy.init_node("writer_sub", anonymous=True)
    count = [0]

    def on_message(msg: String) -> None:
        count[0] += 1
        if msg.data.startswith("last"):
            print(f"got last after {count[0] - 1}", flush=True)
    rospy.Subscriber(TOPIC, String, on_message, queue_size=100000)
    rospy.spin()
    return 0


def publisher(count: int, size: int) -> int:
    from bite.ros.link.writer import Writer
    rospy.init_node("writer_pub")
    writer = Writer(send_timeout=0.5)
    pub = writer.publisher(TOPIC, String)
    deadline = time.time() + 30
    while pub.get_num_connections() < 2 and time.time() < deadline:
        time.sleep(0.01)
    print(f"ready {pub.get_num_connections()}", flush=True)
    sys.stdin.readline()                     # the test has stopped one subscriber
    payload = "x" * size
    for _ in range(count):
        pub.publish(String(data=payload))
    pub.publish(String(data="last"))
    flushed = writer.flush(60.0)
    print(f"flushed {flushed} connections {pub.get_num_connections()}", flush=True)
    sys.stdin.readline()
    return 0


if __name__ == "__main__":
    if sys.argv[1] == "pub":
        sys.exit(publisher(int(sys.argv[2]), int(sys.argv[3])))
    sys.exit(subscriber())
