#!/usr/bin/env python3
"""rostest node for the failure scenarios: watches the robots' events until they halt.

--expect crash     each robot reports the crashing behaviour restarted, then given up
--expect stubborn  each robot reports the stubborn process killed after the grace period
--expect gave_up   each robot's behaviour fails at import, is restarted, gives up, and
                   the robot halts not ok naming the exception (on_gave_up: halt)
crash and stubborn: every robot halts normally. All: no behaviour process is left.
"""
import argparse
import os
import subprocess
import sys
import threading
import time
import unittest

import rospy
import rostest
from bite.team import causes
from bite.msg import Event

ARGS = argparse.Namespace()
CRASH = "RuntimeError: this behaviour crashes on purpose"          # sample.faulty.Crash
NO_MODULE = "ModuleNotFoundError: No module named 'bite_no_such_module'"  # bite_broken


def leftovers(run_id):
    out = subprocess.run(["ps", "-eo", "pid,args"], capture_output=True, text=True).stdout
    return [l for l in out.splitlines() if run_id in l and "BehaviorLauncher.py" in l]


class EventsCheck(unittest.TestCase):
    def test_events(self):
        robots = ARGS.robots.split(",")
        events, lock, halted = [], threading.Lock(), threading.Event()

        def finished(robot):
            mine = [e for e in events if e.robot == robot]
            if ARGS.expect == "stubborn" and not any(e.cause == causes.BEHAVIOUR_KILLED
                                                     for e in mine):
                return False
            return any(e.kind == "HALT" for e in mine)

        def on_event(msg):
            with lock:
                events.append(msg)
                if all(finished(r) for r in robots):
                    halted.set()
        subs = [rospy.Subscriber(f"/{r}/bite/events", Event, on_event) for r in robots]
        self.assertTrue(halted.wait(ARGS.timeout), "every robot halts (and reports its kill)")
        # (a robot's events come in the order it published them: its HALT is its last)
        for robot in robots:
            with lock:
                mine = [e for e in events if e.robot == robot]
            halt = [e for e in mine if e.kind == "HALT"]
            failures = [e.detail for e in mine if e.kind == "FAILURE"]
            if ARGS.expect == "gave_up":
                self.assertEqual(halt[0].cause, causes.BEHAVIOUR_GAVE_UP, halt[0].detail)
                self.assertIn(NO_MODULE, halt[0].detail, "the halt names the exception")
            else:
                self.assertEqual(halt[0].cause, causes.PLAN_FINISHED,
                                 f"{robot} halted normally")
            if ARGS.expect in ("crash", "gave_up"):
                # started again twice (max_restarts), then given up
                node, error = ("crasher", CRASH) if ARGS.expect == "crash" else \
                    ("work", NO_MODULE)
                crashes = (causes.BEHAVIOUR_CRASHED, causes.BEHAVIOUR_GAVE_UP)
                crashed = [e for e in mine if e.kind == "FAILURE" and e.cause in crashes]
                self.assertEqual([(e.node, e.cause) for e in crashed],
                                 [(node, causes.BEHAVIOUR_CRASHED)] * 2 +
                                 [(node, causes.BEHAVIOUR_GAVE_UP)], failures)
                for event in crashed:
                    # the exception where people look: the field, the prose, the log
                    self.assertEqual(event.error, error, event.detail)
                    self.assertIn(error, event.detail)
                    log = event.detail.rsplit("(log: ", 1)[-1].rstrip(")")
                    self.assertTrue(os.path.isfile(log), event.detail)
                    with open(log, encoding="utf-8", errors="replace") as handle:
                        self.assertIn("Traceback (most recent call last)", handle.read())
            elif ARGS.expect == "stubborn":
                killed = [e for e in mine if e.kind == "FAILURE" and
                          e.cause == causes.BEHAVIOUR_KILLED]
                self.assertEqual([e.node for e in killed], ["stubborn"], failures)
                # it was running, listening: not one still starting
                self.assertIn("did not end within 1 s of its stop message (it was "
                              "listening)", killed[0].detail)
                stop = [e for e in mine if e.kind == "STOP" and e.node == "stubborn"][0]
                waited = killed[0].stamp.to_sec() - stop.stamp.to_sec()
                self.assertGreaterEqual(waited, ARGS.grace - 0.05,
                                        "killed only after the grace period")
        run_id = rospy.get_param("/run_id")
        deadline = time.time() + 10
        while leftovers(run_id) and time.time() < deadline:
            time.sleep(0.2)
        self.assertEqual(leftovers(run_id), [], "no behaviour process is left")
        del subs


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--robots", required=True)
    parser.add_argument("--expect", choices=["crash", "stubborn", "gave_up"], required=True)
    parser.add_argument("--grace", type=float, default=1.0)
    parser.add_argument("--timeout", type=float, default=120)
    ARGS, _rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    rospy.init_node("events_check")
    # all of argv: rostest passes --gtest_output (catkin run_tests) or --text (make test)
    rostest.rosrun("bite", "events_check", EventsCheck, sys.argv)
