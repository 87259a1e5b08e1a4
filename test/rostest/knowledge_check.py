#!/usr/bin/env python3
"""rostest node: two robots write the same key at the same moment, many times; every
robot's knowledge base must end with the same value (FUSE `latest`)."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from bite.msg import Event, Status
from bite.srv import GetKnowledge, Update

ROBOTS = ["robot1", "robot2", "robot3", "robot4"]
ROUNDS = 20


class KnowledgeCheck(unittest.TestCase):
    def test_concurrent_writes_converge(self):
        running, halted = set(), set()
        lock = threading.Lock()

        def on_status(msg):
            with lock:
                if any(e.node == "hold" and e.running for e in msg.stack):
                    running.add(msg.robot)

        def on_event(msg):
            with lock:
                if msg.kind == "HALT":
                    halted.add(msg.robot)
        subs = [rospy.Subscriber(f"/{r}/bite/status", Status, on_status) for r in ROBOTS]
        event_subs = [rospy.Subscriber(f"/{r}/bite/events", Event, on_event) for r in ROBOTS]
        deadline = time.time() + 60
        while len(running) < len(ROBOTS) and time.time() < deadline:
            time.sleep(0.05)
        self.assertEqual(sorted(running), ROBOTS, "every robot runs 'hold'")
        # No wait for the heartbeats that tell each knowledge base who depends on
        # EnemyFound: versions written before that arrive by catch-up, later ones live;
        # either way every robot must end with the same value.
        for r in ROBOTS:
            rospy.wait_for_service(f"/{r}/knowledge/update", timeout=30)
        update = {r: rospy.ServiceProxy(f"/{r}/knowledge/update", Update, persistent=True)
                  for r in ROBOTS}
        get = {r: rospy.ServiceProxy(f"/{r}/knowledge/get", GetKnowledge) for r in ROBOTS}
        for i in range(ROUNDS):
            writers = [threading.Thread(target=update[w], args=("EnemyFound", f"{w}-{i}"))
                       for w in ("robot1", "robot2")]
            for t in writers:
                t.start()
            for t in writers:
                t.join()
        values = {}
        deadline = time.time() + 10
        while time.time() < deadline:
            values = {r: get[r]("EnemyFound").value for r in ROBOTS}
            if len(set(values.values())) == 1:
                break
            time.sleep(0.05)
        self.assertEqual(len(set(values.values())), 1, f"all agree: {values}")
        self.assertIn(values["robot1"], (f"robot1-{ROUNDS - 1}", f"robot2-{ROUNDS - 1}"))
        # bite/events is not latched: a HALT published before this node's subscription
        # is connected is lost (it was, once, for a robot that halted 0.3 s before the
        # connection came up), so wait for every connection first.
        deadline = time.time() + 30
        while (any(s.get_num_connections() == 0 for s in event_subs)
               and time.time() < deadline):
            time.sleep(0.05)
        self.assertTrue(all(s.get_num_connections() for s in event_subs),
                        "connected to every robot's bite/events")
        update["robot3"]("Done", "True")
        deadline = time.time() + 30
        while len(halted) < len(ROBOTS) and time.time() < deadline:
            time.sleep(0.05)
        self.assertEqual(sorted(halted), ROBOTS, "Done ends the plan on every robot")
        del subs, event_subs


if __name__ == "__main__":
    rospy.init_node("knowledge_check")
    # all of argv: rostest passes --gtest_output (catkin run_tests) or --text (make test)
    rostest.rosrun("bite", "knowledge_check", KnowledgeCheck, sys.argv)
