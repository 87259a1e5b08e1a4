#!/usr/bin/env python3
"""rostest node: waits for the mission to end, then checks its bag and processes.

Used by the sample_*.test files: the mission watcher writes its verdict after closing the
bag; this test then reads the bag with rosbags and asserts the sample's exact story for
every robot, agreement at every barrier, and that no behaviour process of the run is left.
"""
import argparse
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest

from bite.bagtrace import read_bag
from bite.story import attack_rounds, check_agreement, check_balanced, check_sample

ARGS = argparse.Namespace()


def wait_for(path: str, deadline: float) -> bool:
    while time.time() < deadline:
        if os.path.exists(path):
            return True
        time.sleep(0.2)
    return False


def run_processes(run_id: str, pattern: str):
    """Processes of this ROS run (their --log path carries the run id) matching pattern."""
    out = subprocess.run(["ps", "-eo", "pid,args"], capture_output=True, text=True).stdout
    return [line for line in out.splitlines() if run_id in line and pattern in line]


class MissionCheck(unittest.TestCase):
    def test_mission(self):
        deadline = time.time() + ARGS.timeout
        self.assertTrue(wait_for(ARGS.result, deadline),
                        f"the mission did not end within {ARGS.timeout} s")
        verdict = open(ARGS.result).read()
        run = read_bag(ARGS.bag)
        robots = [f"robot{i}" for i in range(1, ARGS.robots + 1)]
        self.assertEqual(run.robots(), robots, "the bag holds every robot's events")
        if ARGS.killed:
            survivors = [r for r in robots if r != ARGS.killed]
            for robot in survivors:
                kinds = [e.kind for e in run.events if e.robot == robot]
                self.assertIn("HALT", kinds, f"{robot} halted")
                self.assertEqual(attack_rounds(run.events, robot), 2,
                                 f"{robot} went through two attack rounds")
                failures = [e for e in run.events if e.robot == robot and
                            e.kind == "FAILURE" and ARGS.killed in e.team]
                self.assertTrue(failures, f"{robot} declared {ARGS.killed} failed")
            self.assertEqual(check_agreement(run.events), [])
        else:
            self.assertEqual(check_sample(run.events, robots), [])
            self.assertTrue(verdict.startswith("OK"), verdict)
        self.assertEqual(check_balanced([e for e in run.events
                                         if e.robot != ARGS.killed]), [])
        run_id = rospy.get_param("/run_id")
        leftover = run_processes(run_id, "BehaviorLauncher.py")
        end = time.time() + 10
        while leftover and time.time() < end:
            time.sleep(0.2)
            leftover = run_processes(run_id, "BehaviorLauncher.py")
        self.assertEqual(leftover, [], "no behaviour process is left running")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--robots", type=int, required=True)
    parser.add_argument("--bag", required=True)
    parser.add_argument("--result", required=True)
    parser.add_argument("--timeout", type=float, default=240)
    parser.add_argument("--killed", default="")
    ARGS, _rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    rospy.init_node("mission_check")
    rostest.rosrun("bite", "mission_check", MissionCheck, sys.argv[:1])
