"""`bite_mission`: watches a team run, prints its decisions, records it, ends with it.

The sample launch makes this node `required`, so the whole launch returns by itself once
every robot halted (or the survivors halted after a failure). It prints a readable log of
the team's decisions, owns the optional `rosbag record` (stopped with SIGINT so the bag is
closed before the launch ends), and writes the verdict to `--result` when asked, because
roslaunch's own exit code cannot carry it.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import threading
import time
from typing import Dict, List, Optional, Set, Tuple

import rospy
from bite.msg import Event, Status

from bite.team import causes
from bite.ros.names import ORIGINAL_ROOT
from bite.ros.link.master_watch import publishers_answer
from bite.ros.link.reregister import keep_registered
from bite.ros.link.sockets import tune_this_process
from bite.runs.story import STARTUP, check_agreement, check_sample
from bite.team.eventkinds import DETAIL_SHOWN
from bite.team.eventkinds import DECISION, FAILURE, HALT, MERGE, READMIT

GONE_AFTER = 5.0  # a robot whose status we lost for this long has gone
QUIET = (0.3, 2.0, 5.0)   # the end: at least, without a new event, at most (seconds)
UNREACHABLE = 30.0  # or whose node cannot be asked for this long (its host is away)


class Mission:
    def __init__(self, robots: List[str], quiet: bool) -> None:
        self.robots = robots
        self.quiet = quiet
        self.events: List[Event] = []
        self.halted: Dict[str, bool] = {}
        self.failed: Set[str] = set()
        self.gone: Set[str] = set()
        self.seen: Set[str] = set()
        self.unconnected: Dict[str, float] = {}   # since when nothing connects us to it
        self.unreachable: Dict[str, float] = {}   # since when its node cannot be asked
        self.lock = threading.Lock()
        self.last_event = time.time()
        self.done = threading.Event()
        self.start = time.time()

    def on_event(self, msg: Event) -> None:
        with self.lock:
            self.events.append(msg)
            self.last_event = time.time()
            if msg.kind == HALT:
                self.halted[msg.robot] = msg.cause == causes.PLAN_FINISHED
            elif msg.kind == FAILURE and msg.cause in causes.DECLARED_FAILED and msg.team:
                self.failed.add(msg.team[0])
            elif msg.kind == READMIT and msg.team:
                self.failed.discard(msg.team[0])   # heard again: waited for again
            if not self.quiet:
                self._print(msg)
            self._check_done()

    def wait_quiet(self) -> None:
        """After the last halt, wait for the run's tail: the recorder's connections to
        the robots are its own, and across a lossy link they lag behind ours by the
        same retransmissions, so the end waits until no event came for a while."""
        least, quiet, most = QUIET
        end = time.time() + most
        time.sleep(least)
        while time.time() < end:
            with self.lock:
                silent = time.time() - self.last_event
            if silent >= quiet:
                return
            time.sleep(max(0.0, min(quiet - silent, end - time.time())) + 0.01)

    def _check_done(self) -> None:
        """Done once every robot whose main node is still there has halted. A robot
        declared failed is not out for it: after a split every robot may be declared
        failed by some teammate, and be readmitted when the link is back; a dead one is
        gone (watch_nodes)."""
        if all(r in self.halted for r in self.robots if r not in self.gone):
            self.done.set()

    def watch_nodes(self, status_subs: Dict[str, List[rospy.Subscriber]]) -> None:
        """A robot whose main node went away (or never came) without halting is gone.
        Away means unconnected for GONE_AFTER and its node refuses to answer (a killed
        node stays registered with the master, but its port is closed), or cannot be
        asked for UNREACHABLE: on a lossy link between hosts a connection drops and is
        made again, and one question may get no answer. A robot gone that is connected
        again is back."""
        now = time.time()
        suspects = []
        with self.lock:
            for robot, subs in status_subs.items():
                if robot in self.halted:
                    continue
                if any(sub.get_num_connections() > 0 for sub in subs):
                    self.seen.add(robot)
                    self.unconnected.pop(robot, None)
                    self.unreachable.pop(robot, None)
                    if robot in self.gone:
                        self.gone.discard(robot)
                        self._say(robot, "back", "its BITE node is connected again")
                    continue
                if robot in self.gone:
                    continue
                since = self.unconnected.setdefault(robot, now)
                if robot not in self.seen and now - self.start > STARTUP:
                    suspects.append((robot, []))
                elif robot in self.seen and now - since > GONE_AFTER:
                    suspects.append((robot, [s.resolved_name for s in subs]))
        answers = {robot: self._answer(topics) for robot, topics in suspects}
        with self.lock:
            for robot, answer in answers.items():
                if answer is True:
                    self.unconnected[robot] = now     # there, unreachable for now
                    self.unreachable.pop(robot, None)
                    continue
                if answer is None and \
                        now - self.unreachable.setdefault(robot, now) < UNREACHABLE:
                    continue
                self.gone.add(robot)
                if robot not in self.seen:
                    self._say(robot, "gone", f"its BITE node did not come up within "
                                             f"{STARTUP:.0f} s")
                    continue
                self._say(robot, "gone", "its BITE node ended without halting"
                          if answer is False else
                          f"its BITE node could not be asked for {UNREACHABLE:.0f} s")
            self._check_done()

    @staticmethod
    def _answer(topics: List[str]) -> Optional[bool]:
        """Whether a node publishing one of `topics` answers (publishers_answer)."""
        answers = [publishers_answer(t, rospy.get_name()) for t in topics]
        return True if True in answers else (None if None in answers else False)

    def _say(self, robot: str, what: str, detail: str) -> None:
        print(f"{time.time() - self.start:7.2f}s {robot:>10}  {what:8} {detail}",
              flush=True)

    def _print(self, msg: Event) -> None:
        at = time.time() - self.start
        if msg.kind == DECISION:
            what = f"{msg.node} [{','.join(msg.team)}]" + (f" ({msg.params})" if msg.params
                                                           else "")
            if msg.cause in causes.NO_NEW_ENTRY:
                what = f"{msg.detail.split(': ', 1)[-1]} [{','.join(msg.team)}]"
            print(f"{at:7.2f}s {msg.robot:>10}  decided  {what}", flush=True)
        elif msg.kind in DETAIL_SHOWN:
            print(f"{at:7.2f}s {msg.robot:>10}  {msg.kind.lower():8} {msg.detail}", flush=True)


def start_recorder(bag: str, robots: List[str], places: Dict[str, Tuple[str, str]]
                   ) -> Optional[subprocess.Popen]:
    """`rosbag record` of the team topic and every robot's events, status, counters."""
    if not bag:
        return None
    topics = ["/bite/team"] + [f"{p}bite/{t}" for r in robots for p in places[r]
                               for t in ("events", "status", "counters")]
    os.makedirs(os.path.dirname(os.path.abspath(bag)), exist_ok=True)
    return subprocess.Popen(["rosbag", "record", "-q", "-O", bag] + topics,
                            stdout=subprocess.DEVNULL)


def stop_recorder(recorder: subprocess.Popen, bag: str) -> None:
    """Stop it with SIGINT, and wait until the bag is closed. `rosbag record` is a
    wrapper: its recorder renames X.bag.active to X.bag a moment after the wrapper
    returns. The verdict comes only after the bag is closed."""
    recorder.send_signal(signal.SIGINT)
    recorder.wait(timeout=30)
    deadline = time.time() + 30
    while (os.path.exists(bag + ".active") or not os.path.exists(bag)) and \
            time.time() < deadline:
        time.sleep(0.05)


def judged(mission: Mission, sample: bool) -> Tuple[bool, bool, List[str]]:
    """(every robot still there halted ok, the team healed, the story's problems).
    A team that healed (a robot declared failed and heard again, parts merged) tells
    another story than the sample's, by design: then every barrier must have agreed,
    and every robot finished the plan."""
    robots = mission.robots
    ok = mission.done.is_set() and all(mission.halted.get(r, False) for r in robots
                                       if r not in mission.failed | mission.gone)
    ok = ok and len(mission.gone) < len(robots)
    healed = any(e.kind in (READMIT, MERGE) for e in mission.events)
    # a robot that never came up is not a robot that died: the mission did not run as
    # launched (on a lossy link, its roslaunch could not reach the master)
    never = [f"{r}: its BITE node never came up (nothing connected within {STARTUP:.0f} s)"
             for r in robots if r in mission.gone and r not in mission.seen and
             not any(e.robot == r for e in mission.events)]
    if healed:
        return ok, healed, never + check_agreement(mission.events)
    problems = check_sample(mission.events, robots) if sample and ok and \
        not mission.failed and not mission.gone else []
    return ok, healed, never + problems


def gave_up_lines(events: List[Event]) -> List[str]:
    """Each behaviour that crashed once too often, by robot, with its exception: what a
    user debugging a mission looks for first (bite.behaviors.crashnote)."""
    return [f"{e.robot} behaviour {e.behavior} of '{e.node}': " +
            (e.error or "no exception reported (killed, or it exited with an error code)")
            for e in events if e.kind == FAILURE and e.cause == causes.BEHAVIOUR_GAVE_UP]


def from_launch_dir(path: str) -> str:
    """`path` as the user meant it: roslaunch runs its nodes in ROS_HOME (~/.ros), so
    `bag:=run.bag` would land there, and the README's next command, `bite_report
    run.bag`, would not find it. A relative path is taken from the directory roslaunch
    was started in: the shell's PWD, which roslaunch passes on to its nodes."""
    if not path or os.path.isabs(path):
        return path
    return os.path.abspath(os.path.join(os.environ.get("PWD") or os.getcwd(), path))


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="bite_mission")
    parser.add_argument("--robots", type=int, default=0, help="robots robot1..robotN")
    parser.add_argument("--team", default="", help="or the team, comma-separated")
    parser.add_argument("--record", default="", help="record the run into this bag")
    parser.add_argument("--result", default="", help="write OK/FAILED and problems here")
    parser.add_argument("--most", type=int, default=0,
                        help="the most robots the launch file starts (sample.launch: 32)")
    parser.add_argument("--sample", action="store_true",
                        help="check the sample mission's story at the end")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    robots = [t for t in args.team.split(",") if t] or \
        [f"robot{i}" for i in range(1, args.robots + 1)]
    args.record, args.result = from_launch_dir(args.record), from_launch_dir(args.result)
    if not robots:
        parser.error("give --robots N or --team a,b,c")
    if args.most and len(robots) > args.most:
        # the launch file has includes for that many robots: more would wait for ever
        print(f"bite_mission: the launch file starts robot1..robot{args.most} at most, not "
              f"{len(robots)}; give robots:={args.most} or fewer, or write a launch file "
              "with more includes of bite's robot.launch", file=sys.stderr, flush=True)
        return 2
    tune_this_process()     # (bite.ros.link.sockets)
    rospy.init_node("mission")
    keep_registered()
    mission = Mission(robots, args.quiet)
    # each robot's topics in its namespace, or (launched in the root namespace, as the
    # original's launch files do) under /bite/<robot>/ (bite.ros.names)
    places = {r: (f"/{r}/", f"{ORIGINAL_ROOT}/{r}/") for r in robots}
    subs = [rospy.Subscriber(f"{p}bite/events", Event, mission.on_event, queue_size=1000)
            for r in robots for p in places[r]]
    recorder = start_recorder(args.record, robots, places)
    status_subs = {r: [rospy.Subscriber(f"{p}bite/status", Status, lambda _m: None,
                                        queue_size=1) for p in places[r]] for r in robots}
    while not rospy.is_shutdown() and not mission.done.wait(0.2):
        mission.watch_nodes(status_subs)
    mission.wait_quiet()   # the last events and counters of the robots
    if recorder is not None:
        stop_recorder(recorder, args.record)
    del subs
    with mission.lock:
        ok, healed, problems = judged(mission, args.sample)
        gave_up = gave_up_lines(mission.events)
    verdict = "OK" if ok and not problems else "FAILED"
    print(f"mission {verdict}: {len(robots)} robots, {len(mission.failed)} failed, "
          f"{len(mission.gone)} gone, " + ("healed, " if healed else "") +
          f"{time.time() - mission.start:.1f} s" +
          (f", bag {args.record}" if args.record else ""), flush=True)
    for problem in problems:
        print("  problem:", problem, flush=True)
    for line in gave_up:
        print("  gave up:", line, flush=True)
    if args.result:
        with open(args.result, "w", encoding="utf-8") as handle:
            handle.write("\n".join([verdict] + problems +
                                   [f"gave up: {line}" for line in gave_up]) + "\n")
    return 0 if verdict == "OK" else 1
