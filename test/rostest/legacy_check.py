#!/usr/bin/env python3
"""rostest node for the original-style package bite_legacy (legacy_3.test).

Waits for the mission to end by itself, then reads its bag: each robot ran the plan with
the team and params the package's own services gave (found at the original's names),
its behaviours counted a team of three from getKnowledge('Team') in their __init__, and
every robot finished without anyone taken for failed.
"""
import argparse
import sys
import time
import unittest

import rospy
import rostest

from bite.team import causes
from bite.runs.bagtrace import read_bag
from bite.runs.story import check_balanced, starts_of

ARGS = argparse.Namespace()
TEAM = ("r0", "r1", "r2")


class LegacyCheck(unittest.TestCase):
    def test_legacy(self):
        deadline = time.time() + ARGS.timeout
        while time.time() < deadline:
            try:
                open(ARGS.result, encoding="utf-8").close()
                break
            except OSError:
                time.sleep(0.2)
        else:
            self.fail(f"the mission did not end by itself within {ARGS.timeout} s")
        run = read_bag(ARGS.bag)
        # recorded from /bite/<robot>/bite/events: in the root namespace each robot's
        # names are its own, under /bite/<robot>/ (a shared /bite/events would be empty)
        self.assertEqual(run.robots(), list(TEAM), "the bag holds every robot's events")
        common = [("start", TEAM, ""), ("count", TEAM, ""), ("split", TEAM, "")]
        self.assertEqual(starts_of(run.events, "r0"), common + [("side", ("r0",), "left")])
        for robot in ("r1", "r2"):
            self.assertEqual(starts_of(run.events, robot),
                             common + [("side", ("r1", "r2"), "right")])
        self.assertEqual([(e.robot, e.detail) for e in run.events if e.kind == "FAILURE"],
                         [], "nobody was taken for failed, no behaviour crashed")
        self.assertEqual({e.robot: e.cause for e in run.events if e.kind == "HALT"},
                         {r: causes.PLAN_FINISHED for r in TEAM})
        self.assertEqual(check_balanced(run.events), [])
        hellos = {fact[1] for msg in run.team if msg.kind == "FACT"
                  for fact in msg.facts if fact[0] == "Hello"}
        self.assertEqual(hellos, {f"{r}:3" for r in TEAM},
                         "each Count saw a team of three in getKnowledge('Team')")
        # nothing depends on Flank: only broadcast sends it, to the robots it lists
        flanks = {(msg.sender, msg.recipients) for msg in run.team if msg.kind == "FACT"
                  for fact in msg.facts if fact[0] == "Flank"}
        self.assertEqual(flanks, {("r0", ("r1", "r2")), ("r1", ("r0",)), ("r2", ("r0",))})


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bag", required=True)
    parser.add_argument("--result", required=True)
    parser.add_argument("--timeout", type=float, default=180)
    ARGS, _rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    rospy.init_node("legacy_check")
    # all of argv: rostest passes --gtest_output (catkin run_tests) or --text (make test)
    rostest.rosrun("bite", "legacy_check", LegacyCheck, sys.argv)
