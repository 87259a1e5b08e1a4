#!/usr/bin/env python3
"""rostest node: waits for the mission to end, then checks its bag and processes.

Used by the sample_*.test files: the mission watcher writes its verdict after closing the
bag; this test then reads the bag with rosbags and asserts the sample's exact story for
every robot, agreement at every barrier, and that no behaviour process of the run is left.
"""
import argparse
import os
import signal
import subprocess
import sys
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from bite.team import causes
from bite.msg import Event
from std_msgs.msg import String

from bite.runs.bagtrace import read_bag
from bite.runs.report import barrier_of, render
from bite.runs.story import attack_rounds, check_agreement, check_balanced, check_sample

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


def still_running(run_id: str, patterns: list, seconds: float) -> list:
    """The processes matching any of `patterns` still there after waiting up to
    `seconds` for them all to end."""
    end = time.time() + seconds
    while True:
        left = [line for pattern in patterns for line in run_processes(run_id, pattern)]
        if not left or time.time() >= end:
            return left
        time.sleep(0.2)


OWN_NODES = ("bite", "knowledge_base")


def robot_pids(robot: str, nodes=OWN_NODES) -> dict:
    """The process of each of the robot's own `nodes` (not its behaviour processes;
    BITE.py serves the standard methods itself). knowledge_base is a node only where the
    launch starts KnowledgeBase.py (robot.launch knowledge:=false); otherwise it lives in
    BITE.py's process, and there is no other process to find."""
    pids = {}
    master = rosgraph.Master("/mission_check")
    for node in [f"/{robot}/{n}" for n in nodes]:
        try:
            uri = master.lookupNode(node)
        except rosgraph.MasterError:
            if node.endswith("/knowledge_base"):
                continue
            raise
        _code, _msg, pids[node] = xmlrpc.client.ServerProxy(uri).getPid("/mission_check")
    return pids


def signal_nodes(pids: dict, signum: int) -> list:
    for pid in pids.values():
        os.kill(pid, signum)
    rospy.loginfo("mission_check: sent %s to %s", signal.Signals(signum).name, list(pids))
    return list(pids)


def kill_robot(robot: str) -> list:
    """SIGKILL the robot's own nodes (no goodbye); its behaviour processes must notice by
    themselves that their BITE node is gone."""
    return signal_nodes(robot_pids(robot, ARGS.kill_nodes.split(",")), signal.SIGKILL)


def pause_robot(robot: str, seconds: float) -> list:
    """SIGSTOP the robot's own nodes for `seconds`, then SIGCONT them: a robot frozen (a
    loaded machine, a debugger) past the failure timeout, that then runs on. (The pids
    are asked for once: a stopped node cannot answer getPid.)"""
    pids = robot_pids(robot)
    signal_nodes(pids, signal.SIGSTOP)
    time.sleep(seconds)                  # the pause itself, not a wait for an event
    return signal_nodes(pids, signal.SIGCONT)


class Killer:
    """Kills (or pauses) ARGS.killed's nodes when it starts ARGS.kill_on."""

    def __init__(self) -> None:
        self.done = threading.Event()
        self.nodes = []
        self.sub = rospy.Subscriber(f"/{ARGS.killed}/bite/events", Event, self.on_event)

    def on_event(self, msg: Event) -> None:
        if msg.kind == "START" and msg.node == ARGS.kill_on and not self.done.is_set():
            self.done.set()
            if ARGS.pause:
                threading.Thread(target=self._pause, daemon=True).start()
            else:
                self.nodes = kill_robot(ARGS.killed)

    def _pause(self) -> None:
        self.nodes = pause_robot(ARGS.killed, ARGS.pause)


class Standbys:
    """The pre-started launchers each robot gave an assignment: BITE sends it on the
    launcher's own latched <robot>/standby_<n>/control (n counts up from 1 per robot)."""

    MOST = 60    # launchers per robot looked at: far more than a sample mission uses

    def __init__(self, robots) -> None:
        self.lock = threading.Lock()
        self.names = {robot: set() for robot in robots}
        self.subs = [rospy.Subscriber(f"/{r}/standby_{n}/control", String, self.on_control,
                                      callback_args=(r, f"standby_{n}"))
                     for r in robots for n in range(1, self.MOST + 1)]

    def on_control(self, msg: String, where) -> None:
        robot, name = where
        if msg.data.startswith("assign\t"):
            with self.lock:
                self.names[robot].add(name)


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
                rounds = attack_rounds(run.events, robot)
                if ARGS.pause:
                    # where the others are when the paused robot is heard again decides
                    # the merge: in the patrol, the patrol is allocated again; further on,
                    # the team votes on the root's node, and may run an attack again
                    # (one per merge at most)
                    merges = kinds.count("MERGE")
                    self.assertTrue(2 <= rounds <= 2 + merges,
                                    f"{robot} went through two attack rounds, and one "
                                    f"more at most per merge: {rounds} rounds, "
                                    f"{merges} merges")
                else:
                    self.assertEqual(rounds, 2, f"{robot} went through two attack rounds")
                failures = [e for e in run.events if e.robot == robot and
                            e.kind == "FAILURE" and ARGS.killed in e.team]
                self.assertTrue(failures, f"{robot} declared {ARGS.killed} failed")
            self.assertEqual(check_agreement([e for e in run.events
                                              if e.robot != ARGS.killed]), [])
            if ARGS.pause:
                # it ran on after the pause: heard again, it was readmitted, and the
                # three finished the plan as one team
                halts = [e.cause for e in run.events
                         if e.robot == ARGS.killed and e.kind == "HALT"]
                self.assertEqual(halts, [causes.PLAN_FINISHED], f"{ARGS.killed} finished")
                for robot in survivors:
                    readmitted = [e for e in run.events if e.robot == robot and
                                  e.kind == "READMIT" and tuple(e.team) == (ARGS.killed,)]
                    self.assertTrue(readmitted, f"{robot} readmitted {ARGS.killed}")
                last = {}
                for e in run.events:
                    if e.kind == "DECISION":
                        last[e.robot] = (barrier_of(e), tuple(e.team))
                self.assertEqual(len(set(last.values())), 1,
                                 f"the last decision is the same for all: {last}")
                self.assertEqual(next(iter(last.values()))[1], tuple(robots),
                                 "and the whole team's")
                self.assertEqual(check_agreement(run.events), [])
                declared = [e for e in run.events if e.robot == ARGS.killed and
                            e.kind == "FAILURE" and e.cause in causes.DECLARED_FAILED]
                self.assertEqual(declared, [], f"{ARGS.killed} did not take its own "
                                 "pause for its teammates' silence")
        else:
            self.assertEqual(check_sample(run.events, robots), [])
            self.assertTrue(verdict.startswith("OK"), verdict)
            page = render(run, "check")
            for robot in robots:
                self.assertIn(f">{robot}<", page, "the report names every robot")
            for event in run.events:
                if event.kind == "START":
                    self.assertIn(event.entry, page, "the report names every entry")
                if event.kind == "DECISION":
                    self.assertIn(barrier_of(event), page, "and every decision")
        self.assertEqual(check_balanced([e for e in run.events
                                         if e.robot != ARGS.killed]), [])
        if ARGS.prestart:
            with STANDBYS.lock:
                for robot, names in STANDBYS.names.items():
                    # more launchers used than the pool holds: they were replaced
                    self.assertGreater(len(names), ARGS.prestart,
                                       f"{robot} used and refilled its pre-started "
                                       f"launchers: {sorted(names)}")
        if ARGS.killed:
            self.assertTrue(KILLER.done.is_set(), f"{ARGS.killed} was killed")
            self.assertIn(f"/{ARGS.killed}/bite", KILLER.nodes)
        for cause in ARGS.dropped:
            total = sum(c["dropped"].get(cause, 0) for c in run.counters.values())
            self.assertGreater(total, 0, f"counters show drops for {cause}: {run.counters}")
        run_id = rospy.get_param("/run_id")
        self.assertEqual(still_running(run_id, ["BehaviorLauncher.py"], 10), [],
                         "no behaviour process is left running")
        # the standard service nodes end by themselves a few seconds after their robot
        # halted (they learn it from the latched bite/halted), so a launch can end
        methods = ["Vote.py", "Allocate.py", "StandardMethods.py"]
        self.assertEqual(still_running(run_id, methods, 15), [],
                         "the allocate and vote nodes ended after the halt")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--robots", type=int, required=True)
    parser.add_argument("--bag", required=True)
    parser.add_argument("--result", required=True)
    parser.add_argument("--timeout", type=float, default=240)
    parser.add_argument("--killed", default="", help="robot to SIGKILL mid-mission")
    parser.add_argument("--kill-nodes", default=",".join(OWN_NODES),
                        help="which of its own nodes: bite alone leaves its knowledge "
                             "base sending to the team")
    parser.add_argument("--kill-on", default="wait_for_information",
                        help="kill when that robot starts this node")
    parser.add_argument("--pause", type=float, default=0.0,
                        help="instead of killing, stop --killed's nodes this many seconds")
    parser.add_argument("--dropped", action="append", default=[],
                        help="a drop cause the robots' counters must show")
    parser.add_argument("--prestart", type=int, default=0,
                        help="pre-started launchers per robot the run was given")
    ARGS, _rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    rospy.init_node("mission_check")
    KILLER = Killer() if ARGS.killed else None
    STANDBYS = Standbys([f"robot{i}" for i in range(1, ARGS.robots + 1)])
    # all of argv: rostest passes --gtest_output (catkin run_tests) or --text (make test)
    rostest.rosrun("bite", "mission_check", MissionCheck, sys.argv)
