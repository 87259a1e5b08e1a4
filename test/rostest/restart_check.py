#!/usr/bin/env python3
"""restart_3.test: robot2's BITE.py dies while it patrols and roslaunch starts it again.

What a user checks: its teammates say it started again, it is allocated its part of the
patrol again (not sent back to the root), its behaviour processes from before the crash
are gone, and the three robots finish the plan together.
"""
import os
import signal
import threading
import time
import unittest

import rospy
import rostest
from bite.msg import Event

from mission_check import robot_pids, still_running

ROBOTS = ["robot1", "robot2", "robot3"]
VICTIM = "robot2"
CHILDREN_OF_PATROL = ("search_enemy", "wait_for_information")


class Events:
    """Every robot's bite/events, in arrival order, and a condition to wait on."""

    def __init__(self) -> None:
        self.lock = threading.Condition()
        self.seen = []
        self.subs = [rospy.Subscriber(f"/{r}/bite/events", Event, self.on_event)
                     for r in ROBOTS]

    def on_event(self, msg: Event) -> None:
        with self.lock:
            self.seen.append((time.time(), msg))
            self.lock.notify_all()

    def wait(self, test, seconds: float) -> bool:
        end = time.time() + seconds
        with self.lock:
            while not test(self.seen):
                left = end - time.time()
                if left <= 0:
                    return False
                self.lock.wait(left)
            return True


def patrolling(seen) -> bool:
    return any(m.robot == VICTIM and m.kind == "START" and m.node in CHILDREN_OF_PATROL
               for _t, m in seen)


def all_halted(seen) -> bool:
    return {m.robot for _t, m in seen if m.kind == "HALT"} == set(ROBOTS)


class RestartCheck(unittest.TestCase):
    def test_restarted_robot_rejoins(self):
        events = EVENTS
        self.assertTrue(events.wait(patrolling, 120.0), f"{VICTIM} never patrolled")
        pid = robot_pids(VICTIM)[f"/{VICTIM}/bite"]
        os.kill(pid, signal.SIGKILL)
        killed = time.time()
        rospy.loginfo("restart_check: killed /%s/bite (pid %d)", VICTIM, pid)
        self.assertTrue(events.wait(all_halted, 200.0), "the three did not all halt")
        with events.lock:
            seen = list(events.seen)
        after = [m for t, m in seen if t > killed]
        for robot in ROBOTS:
            if robot != VICTIM:
                told = [m for m in after if m.robot == robot and m.kind == "READMIT"
                        and tuple(m.team) == (VICTIM,)]
                self.assertTrue(told, f"{robot} said {VICTIM} started again")
        back = [m for m in after if m.robot == VICTIM and m.kind == "DECISION"]
        self.assertTrue(back, f"{VICTIM} decided again after its restart")
        first = back[0]
        self.assertIn(first.node, CHILDREN_OF_PATROL,
                      f"{VICTIM} was given its part of the patrol again: {first}")
        self.assertTrue(first.detail.startswith("expand:") and "." in first.detail,
                        f"at the team's merge barrier, not the root: {first.detail}")
        halts = {m.robot: m.detail for _t, m in seen if m.kind == "HALT"}
        self.assertEqual(halts, {r: "plan finished" for r in ROBOTS})
        last = {}
        for _t, m in seen:
            if m.kind == "DECISION":
                last[m.robot] = (m.detail.split(" ")[0].rstrip(":"), tuple(m.team))
        self.assertEqual(len(set(last.values())), 1, f"one last decision: {last}")
        self.assertEqual(next(iter(last.values()))[1], tuple(ROBOTS))
        run_id = rospy.get_param("/run_id")
        self.assertEqual(still_running(run_id, ["BehaviorLauncher.py"], 10), [],
                         "no behaviour process is left running")


if __name__ == "__main__":
    rospy.init_node("restart_check")
    EVENTS = Events()
    rostest.rosrun("bite", "restart_check", RestartCheck)
