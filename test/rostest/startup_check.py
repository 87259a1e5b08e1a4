#!/usr/bin/env python3
"""rostest node: BITE.py refuses bad input with one clear message and a non-zero exit.

Runs BITE.py as a user would (with the test's master): a plan naming an unregistered
behaviour, a plan with three mistakes, a missing team argument, an unknown FUSE policy, timings that cannot work.
"""
import os
import subprocess
import sys
import unittest

import rospkg
import rostest

PLANS = os.path.join(rospkg.RosPack().get_path("bite"), "test", "plans")


def bite(*args):
    return subprocess.run(["rosrun", "bite", "BITE.py", *args], capture_output=True,
                          text=True, timeout=120)


class StartupCheck(unittest.TestCase):
    def test_unregistered_behaviour(self):
        done = bite("bite_fixtures", "robot1", "robot1,robot2",
                    f"_plan_file:={PLANS}/unknown_behavior.xml", "__name:=bite_unknown")
        self.assertNotEqual(done.returncode, 0)
        self.assertNotIn("Traceback", done.stderr)
        self.assertIn("'Teleport'", done.stderr)
        self.assertIn("not registered", done.stderr)
        self.assertIn("unknown_behavior.xml:", done.stderr)

    def test_plan_with_three_mistakes(self):
        done = bite("bite_fixtures", "robot1", "robot1",
                    f"_plan_file:={PLANS}/three_mistakes.xml",
                    "__name:=bite_bad_plan")
        self.assertEqual(done.returncode, 1)
        self.assertNotIn("Traceback", done.stderr)
        lines = [l for l in done.stderr.splitlines() if "three_mistakes.xml:" in l]
        self.assertEqual(len(lines), 3, done.stderr)

    def test_missing_team(self):
        done = bite("bite", "robot1", "__name:=bite_no_team")
        self.assertEqual(done.returncode, 2)
        self.assertIn("usage: BITE.py <package> <robot> <member1,...,memberN>", done.stderr)
        self.assertNotIn("Traceback", done.stderr)

    def test_unknown_fuse_policy(self):
        done = bite("bite", "robot1", "robot1", "_fuse:=newest", "__name:=bite_bad_fuse")
        self.assertEqual(done.returncode, 2)
        self.assertIn("fuse", done.stderr)
        self.assertIn("'newest'", done.stderr)
        self.assertNotIn("Traceback", done.stderr)

    def test_timings_that_cannot_work(self):
        done = bite("bite", "robot1", "robot1,robot2", "_heartbeat_period:=1.5",
                    "__name:=bite_bad_timing")
        self.assertEqual(done.returncode, 2)
        self.assertIn("heartbeat_period (1.5 s) must be less than half of failure_timeout",
                      done.stderr)
        self.assertNotIn("Traceback", done.stderr)


if __name__ == "__main__":
    # all of argv: rostest passes --gtest_output (catkin run_tests) or --text (make test)
    rostest.rosrun("bite", "startup_check", StartupCheck, sys.argv)
