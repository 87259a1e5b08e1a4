"""Behaviours of the benchmark plan (bench/plans/toggle.xml)."""
import time

import rospy
from std_msgs.msg import String

from BehaviorBase import BehaviorBase

_marks = None


def mark(text: str) -> None:
    """Publish 'robot node kind wall-time' on /bench/marks for the harness."""
    global _marks
    if _marks is None:
        _marks = rospy.Publisher("/bench/marks", String, queue_size=100, latch=False)
        time.sleep(0.3)   # let the harness connect before the first mark
    _marks.publish(String(data=text))


class Toggler(BehaviorBase):
    """At a: clear B, then (first robot only) set A after a pause. At b: the mirror."""

    def run(self):
        mine, other = ("A", "B") if self.node == "a" else ("B", "A")
        mark(f"{self.robotName} {self.node} run {time.time():.6f}")
        self.update(other, "False")
        if self.robotName != sorted(self.team)[0]:
            return
        if self.sleep(float(rospy.get_param("/bench/pause", 0.5))):
            made = time.time()
            self.update(mine, "True")
            mark(f"{self.robotName} {self.node} made {made:.6f}")
