#!/usr/bin/env python3
"""restart_3.test: robot2's BITE.py, and with it the knowledge base in its process, dies
while it patrols and roslaunch starts it again; restart_kb_3.test: robot1's knowledge base
alone (a node of its own there, robot.launch knowledge:=false), while it waits for
information (it counts the searchers' reports).

What a user checks: when BITE.py restarted, its teammates say it started again, it is
allocated its part again where the team is (not sent back to the root) and its behaviour
processes from before the crash are gone; when the knowledge base restarted, the story is
the undisturbed one (no report lost or counted twice); either way the three robots
finish the plan together.
"""
import argparse
import os
import sys
import signal
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from bite.team import causes
from bite.msg import Event
from bite.srv import GetKnowledge

from bite.runs.story import check_sample
from mission_check import robot_pids, still_running

ROBOTS = ["robot1", "robot2", "robot3"]
CHILDREN_OF_PATROL = ("search_enemy", "wait_for_information")
CONDITION_KEYS = ("Attack", "AllRobotsReachedDestination", "EnemyDestroyed",
                  "OddNumberOfEnemiesDestroyed", "EnemyFound", "ReachedDestination")
ARGS = argparse.Namespace(victim="robot2", kill=["bite"])


def node_pid(name: str):
    """The process of node `name` as the master knows it now (None: not registered or
    not answering)."""
    try:
        uri = rosgraph.Master("/restart_check").lookupNode(name)
        return xmlrpc.client.ServerProxy(uri).getPid("/restart_check")[2]
    except Exception:  # noqa: BLE001 - not there (yet)
        return None


class Events:
    """Every robot's bite/events, in arrival order, and a condition to wait on."""

    def __init__(self) -> None:
        self.lock = threading.Condition()
        self.seen = []
        self.beliefs = {}
        self.subs = [rospy.Subscriber(f"/{r}/bite/events", Event, self.on_event)
                     for r in ROBOTS]

    def on_event(self, msg: Event) -> None:
        if msg.kind == "HALT":
            # what its knowledge base believes at the end, asked before it exits
            threading.Thread(target=self.ask_beliefs, args=(msg.robot,), daemon=True).start()
        with self.lock:
            self.seen.append((time.time(), msg))
            self.lock.notify_all()

    def ask_beliefs(self, robot: str) -> None:
        try:
            get = rospy.ServiceProxy(f"/{robot}/knowledge/get", GetKnowledge)
            beliefs = {key: get(key).value for key in CONDITION_KEYS}
        except (rospy.ServiceException, rospy.ROSException) as error:
            beliefs = {"error": str(error)}
        with self.lock:
            self.beliefs[robot] = beliefs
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
    return any(m.robot == ARGS.victim and m.kind == "START" and
               m.node in CHILDREN_OF_PATROL for _t, m in seen)


def all_halted(seen) -> bool:
    return {m.robot for _t, m in seen if m.kind == "HALT"} == set(ROBOTS)


class RestartCheck(unittest.TestCase):
    def test_restarted_robot_rejoins(self):
        events = EVENTS
        victim = ARGS.victim
        self.assertTrue(events.wait(patrolling, 120.0), f"{victim} never patrolled")
        pids = robot_pids(victim)
        for node in ARGS.kill:
            pid = pids[f"/{victim}/{node}"]
            os.kill(pid, signal.SIGKILL)
            rospy.loginfo("restart_check: killed /%s/%s (pid %d)", victim, node, pid)
        killed = time.time()
        if "knowledge_base" in ARGS.kill:
            old = pids[f"/{victim}/knowledge_base"]
            end = killed + 30.0
            while node_pid(f"/{victim}/knowledge_base") in (None, old) and \
                    time.time() < end:
                time.sleep(0.2)     # polling the master, with a deadline
            self.assertNotIn(node_pid(f"/{victim}/knowledge_base"), (None, old),
                             "roslaunch started the knowledge base again")
        self.assertTrue(events.wait(all_halted, 200.0), "the three did not all halt")
        with events.lock:
            seen = list(events.seen)
        after = [m for t, m in seen if t > killed]
        if "bite" in ARGS.kill:
            for robot in ROBOTS:
                if robot != victim:
                    told = [m for m in after if m.robot == robot and m.kind == "READMIT"
                            and tuple(m.team) == (victim,)]
                    self.assertTrue(told, f"{robot} said {victim} started again")
            back = [m for m in after if m.robot == victim and m.kind == "DECISION"]
            self.assertTrue(back, f"{victim} decided again after its restart")
            # where the team is when it comes back (the patrol, or the attack if the
            # restart took longer): its first decision is at a merge barrier its
            # teammates started, not at the root's expansion of the run's start
            first = back[0]
            merges = {m.barrier for m in after if m.kind == "MERGE" and m.robot != victim}
            self.assertIn(first.barrier, merges,
                          f"{victim} rejoined at the team's merge: {first}")
            start = next(m for _t, m in seen if m.kind == "DECISION")
            self.assertNotEqual(first.barrier, start.barrier, "not at the root")
        else:
            # its main node lived on: nobody took it for failed, and the story is the
            # one the sample tells undisturbed
            self.assertEqual([m for m in after if m.kind == "READMIT" or (
                m.kind == "FAILURE" and m.cause in causes.DECLARED_FAILED)], [])
            self.assertEqual(check_sample([m for _t, m in seen], ROBOTS), [])
            # and every knowledge base ends believing the same (the restarted one was
            # caught up, and what it wrote after the restart reached the others)
            self.assertTrue(events.wait(lambda _s: len(events.beliefs) == len(ROBOTS),
                                        10.0), f"beliefs: {events.beliefs}")
            first = events.beliefs[ROBOTS[0]]
            self.assertNotIn("error", first)
            for robot in ROBOTS[1:]:
                self.assertEqual(events.beliefs[robot], first, f"{robot} and {ROBOTS[0]}")
        halts = {m.robot: m.cause for _t, m in seen if m.kind == "HALT"}
        self.assertEqual(halts, {r: causes.PLAN_FINISHED for r in ROBOTS})
        last = {}
        for _t, m in seen:
            if m.kind == "DECISION":
                last[m.robot] = (m.barrier, tuple(m.team))
        self.assertEqual(len(set(last.values())), 1, f"one last decision: {last}")
        self.assertEqual(next(iter(last.values()))[1], tuple(ROBOTS))
        run_id = rospy.get_param("/run_id")
        self.assertEqual(still_running(run_id, ["BehaviorLauncher.py"], 10), [],
                         "no behaviour process is left running")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--victim", default="robot2")
    parser.add_argument("--kill", default="bite",
                        help="the victim's nodes to SIGKILL, comma-separated (bite, "
                             "knowledge_base where it is a node of its own)")
    parsed, _rostest_args = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    ARGS.victim, ARGS.kill = parsed.victim, parsed.kill.split(",")
    rospy.init_node("restart_check")
    EVENTS = Events()
    rostest.rosrun("bite", "restart_check", RestartCheck)
