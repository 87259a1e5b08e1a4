#!/usr/bin/env python3
"""rostest node for your own missions: passes when bite_mission wrote OK to the file.

  <node name="mission" pkg="bite" type="bite_mission" args="--robots 2 --result F"/>
  <test test-name="mission_halts" pkg="bite" type="mission_result.py" args="F"/>

rostest hands a test node `--gtest_output=xml:PATH` (or `--text`) after its own args and
reads the result from PATH, so all of argv goes on to rostest.rosrun: a node that kept only
argv[0] wrote its result elsewhere and rostest said "did not generate test results". A
failure is one line (the verdict and its problems), which rostest prints as the reason.
"""
import os
import sys
import time
import unittest

import rospy
import rostest

RESULT = ""


def result_path(argv: list) -> str:
    """The first argument that is neither an option nor a ROS remapping: the result file."""
    for arg in argv[1:]:
        if not arg.startswith("-") and ":=" not in arg:
            return arg
    return ""


class MissionResult(unittest.TestCase):
    def test_mission_ended_ok(self):
        if not RESULT:
            self.fail("mission_result.py needs the result file bite_mission writes "
                      "(args=\"$(arg result)\" in the test's <test> tag)")
        limit = float(rospy.get_param("~timeout", 220))
        deadline = time.time() + limit
        while not os.path.exists(RESULT) and time.time() < deadline:
            time.sleep(0.2)
        if not os.path.exists(RESULT):
            self.fail(f"the mission did not end within {limit:g} s (no verdict in {RESULT})")
        with open(RESULT, encoding="utf-8") as handle:
            lines = [line.strip() for line in handle.read().splitlines() if line.strip()]
        if not lines or lines[0] != "OK":
            self.fail("mission " + "; ".join(lines or ["wrote an empty verdict"]))


if __name__ == "__main__":
    rospy.init_node("mission_result")
    RESULT = result_path(rospy.myargv(sys.argv))
    rostest.rosrun("bite", "mission_result", MissionResult, sys.argv)
