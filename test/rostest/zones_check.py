#!/usr/bin/env python3
"""rostest node for the bite_zones user package (zones_5.test, zones_disagree_5.test).

Waits for the mission to end by itself, then reads its bag: every robot ran what the
package's allocation gave it, with its own params (each picker its zone, the guard its
gate); no robot was taken for failed; every robot finished the plan. With --inconsistent
the service's disagreement (the pickers take the guard along, the guard goes alone) is
named by every robot involved, with both answers, within the failure timeout, and the
pickers search without the guard.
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
TEAM = ("w1", "w2", "w3", "w4", "w5")
PICKERS = TEAM[:4]
FAILURE_TIMEOUT = 2.0


def wait_for(path: str, deadline: float) -> bool:
    while time.time() < deadline:
        try:
            with open(path, encoding="utf-8"):
                return True
        except OSError:
            time.sleep(0.2)
    return False


class ZonesCheck(unittest.TestCase):
    def test_zones(self):
        self.assertTrue(wait_for(ARGS.result, time.time() + ARGS.timeout),
                        f"the mission did not end by itself within {ARGS.timeout} s")
        run = read_bag(ARGS.bag)
        self.assertEqual(run.robots(), list(TEAM), "the bag holds every robot's events")
        for index, robot in enumerate(PICKERS):
            # With --inconsistent a picker's own answer takes the guard along; it starts
            # `pick` with the pickers when it heard the guard's answer first, or with its
            # own answer's team when it took a teammate's decision at `pick` first (the
            # disagreement, checked below, then leaves the guard out).
            teams = [PICKERS, TEAM] if ARGS.inconsistent else [PICKERS]
            self.assertIn(starts_of(run.events, robot), [[
                ("mission", TEAM, ""), ("pick", team, f"zone-{index}"),
                ("search", PICKERS, "")] for team in teams],
                f"{robot} picked its own zone, and searched it with the pickers")
        self.assertEqual(starts_of(run.events, "w5"), [("mission", TEAM, ""),
                                                       ("guard", ("w5",), "gate")])
        self.assertEqual([(e.robot, e.detail) for e in run.events if e.kind == "FAILURE"],
                         [], "nobody was taken for failed")
        halts = {e.robot: e.cause for e in run.events if e.kind == "HALT"}
        self.assertEqual(halts, {r: causes.PLAN_FINISHED for r in TEAM})
        self.assertEqual(check_balanced(run.events), [])
        reports = [e for e in run.events if e.kind == "DISAGREEMENT"]
        if not ARGS.inconsistent:
            self.assertEqual(reports, [])
            return
        decided = {}          # when each robot took its answer at the root's allocation
        for event in run.events:
            if event.kind == "DECISION" and event.node in ("pick", "guard"):
                decided.setdefault(event.robot, event.stamp)
        for robot in PICKERS:
            # each side names its own answer and the teammate that answered otherwise
            [named] = [e for e in reports if e.robot == robot]
            self.assertEqual((named.node, named.team, named.peer), ("pick", TEAM, "w5"))
            self.assertEqual(named.cause, causes.ALLOCATION)
            self.assertLessEqual(0, named.stamp - decided[robot])
            self.assertLessEqual(named.stamp - decided[robot], FAILURE_TIMEOUT)
            [seen] = [e for e in reports if e.robot == "w5" and e.peer == robot]
            self.assertEqual((seen.node, seen.team), ("guard", ("w5",)))
            self.assertEqual(seen.barrier, named.barrier)
            self.assertLessEqual(0, seen.stamp - decided["w5"])
            self.assertLessEqual(seen.stamp - decided["w5"], FAILURE_TIMEOUT)
        self.assertEqual(len(reports), 2 * len(PICKERS), "each disagreement named once")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--bag", required=True)
    parser.add_argument("--result", required=True)
    parser.add_argument("--inconsistent", action="store_true")
    parser.add_argument("--timeout", type=float, default=180)
    ARGS, _rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    rospy.init_node("zones_check")
    # all of argv: rostest passes --gtest_output (catkin run_tests) or --text (make test)
    rostest.rosrun("bite", "zones_check", ZonesCheck, sys.argv)
