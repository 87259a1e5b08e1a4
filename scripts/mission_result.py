#!/usr/bin/env python3
"""rostest node for your own missions: passes when bite_mission wrote OK to the file.

  <node name="mission" pkg="bite" type="bite_mission" args="--robots 2 --result F"/>
  <test test-name="mission_halts" pkg="bite" type="mission_result.py" args="F"/>
"""
import os
import sys
import time
import unittest

import rospy
import rostest

RESULT = ""


class MissionResult(unittest.TestCase):
    def test_mission_ended_ok(self):
        limit = float(rospy.get_param("~timeout", 220))
        deadline = time.time() + limit
        while not os.path.exists(RESULT) and time.time() < deadline:
            time.sleep(0.2)
        self.assertTrue(os.path.exists(RESULT), f"the mission did not end within {limit} s")
        with open(RESULT, encoding="utf-8") as handle:
            verdict = handle.read()
        self.assertTrue(verdict.startswith("OK"), verdict)


if __name__ == "__main__":
    rospy.init_node("mission_result")
    RESULT = rospy.myargv(sys.argv)[1]
    rostest.rosrun("bite", "mission_result", MissionResult, sys.argv[:1])
