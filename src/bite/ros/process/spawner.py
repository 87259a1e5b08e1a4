"""Behaviour processes of one robot, each a ROS node started through ROSLaunch.

Start = `roslaunch.scriptapi.ROSLaunch().launch(Node(...BehaviorLauncher.py...))` in the
robot's namespace, named after node, params and entry so names never collide. Stop = the
entry's id on the latched `bite/terminate` topic (the behaviour runs `onTerminate` and
ends itself), then a bounded grace period, then SIGKILL: roslaunch's own stop() would wait
15 s for a process that ignores SIGINT. A process that ends on its own is reported.

With `prestart` > 0, that many launchers per robot are started ahead (still ROSLaunch
processes of BehaviorLauncher.py, with `--standby NAME`), fully connected and waiting; a
start then only publishes the assignment, which takes milliseconds instead of a Python
process start-up. Their node names are `standby_<n>`. Each has a latched control topic
of its own (`standby_<n>/control`: its assignment, later its stop), so a start or a stop
wakes the one process it is for, not every launcher of the robot.
A used launcher is replaced REFILL_DELAY seconds later (one that ended by itself at
once), one at a time, and only while the robot is not deciding: a Python start-up costs about half a second of CPU, which at
the moment of a decision would be taken from the teammates still deciding.
"""
from __future__ import annotations

import os
import re
import shlex
import shutil
import signal
import threading
import time
from collections import deque
from dataclasses import dataclass
from typing import Deque, Dict, List, Optional, Tuple

import roslaunch
import rospy
from std_msgs.msg import String

from bite.behaviors import crashnote
from bite.behaviors.crashnote import CrashNote
from bite.team.messages import Entry
from bite.ros.process import slow_process_monitor
from bite.ros.link.master_watch import master_refuses
from bite.ros.names import robot_name, robot_namespace
from bite.ros.link.writer import Writer

LAUNCHER_PATIENCE = 30.0   # seconds roslaunch's launcher may take to reach the master
LAUNCHER_BUSY_PATIENCE = 300.0   # the same, while the master's port does not refuse
REFILL_DELAY = 1.0      # seconds from using a pre-started launcher to replacing it
REFILL_SPACING = 0.5    # seconds between two replacement launchers of one robot


@dataclass
class _Running:
    entry: Entry
    process: object
    stop_deadline: float = 0.0
    control: Optional["_Control"] = None    # a pre-started launcher's own topic


class _Control:
    """The latched control topic of one pre-started launcher. Its whole history is sent
    each time (the assignment, then the stop), so a late subscriber misses nothing."""

    def __init__(self, writer: Writer, name: str) -> None:
        self.writer = writer
        self.publication = writer.publisher(f"{name}/control", String, latch=True)
        # (`name` is the launcher's whole name: robot_name(robot, "standby_<n>"))
        self.lines: List[str] = []

    def send(self, line: str) -> None:
        self.lines.append(line)
        self.publication.publish(String(data="\n".join(self.lines)))

    def close(self) -> None:
        self.writer.unregister(self.publication)


def node_name(entry: Entry) -> str:
    """A valid, unique ROS node name for an entry: node, params, then the entry id."""
    base = "_".join(p for p in (entry.node, entry.params.replace(",", "_")) if p)
    base = re.sub(r"[^A-Za-z0-9_]", "_", base)
    if not base or not base[0].isalpha():
        base = "b_" + base
    return f"{base}_{entry.ident[:8]}"


class Spawner:
    """Starts, stops and watches the behaviour processes of `robot`."""

    def __init__(self, robot: str, package: str, writer: Writer, grace: float,
                 output: str = "log", prestart: int = 0) -> None:
        self.robot = robot
        self.package = package
        self.grace = grace
        self.output = output
        self.prestart = max(0, prestart)
        self.writer = writer
        self._refills: Deque[float] = deque()     # when each missing launcher is due
        self._standbys: Dict[str, Tuple[object, _Control]] = {}   # name: process, control
        self._standby_failures = 0
        self._counter = 0
        self._lock = threading.Lock()
        self._running: Dict[str, _Running] = {}
        # stopped entries killed after the grace period, with what to say of each
        self.killed: List[Tuple[Entry, str]] = []
        self._terminated: Deque[str] = deque(maxlen=64)
        # where a crashing behaviour process leaves its exception (bite.behaviors.crashnote)
        self.crash_dir = crashnote.new_folder(robot)
        self._terminate_pub = writer.publisher(robot_name(robot, "bite/terminate"), String,
                                               latch=True)
        slow_process_monitor.slow_down()
        self._launch = self._start_launcher()
        if self.prestart:
            self._older_sub = rospy.Subscriber(robot_name(robot, "bite/standby"), String,
                                               self._on_older_launcher, queue_size=100)
            for _ in range(self.prestart):
                self._launch_standby()

    @staticmethod
    def _start_launcher() -> "roslaunch.scriptapi.ROSLaunch":
        """roslaunch's in-process launcher. Its start asks the master a few questions,
        with short timeouts, and gives up at the first unanswered one: roslaunch's own
        error when it finds no master, a socket's (TimeoutError, a reset) when a later
        question times out. On a lossy link between hosts either happens while the
        master is there, and so does it when a master busy with the start of many
        robots takes over 5 s to answer (32 robots on 2 cores; roslaunch then even tries
        to start a master of its own, which finds the port taken). So the start is
        tried again for a while, and for longer while the master's port does not refuse
        connections: a busy master's takes them, or lets them time out once its listen
        queue is full (bite.ros.link.master_watch.master_refuses, as MasterWatch asks)."""
        began = time.time()
        while True:
            launch = roslaunch.scriptapi.ROSLaunch()
            try:
                launch.start()
                return launch
            except (roslaunch.core.RLException, OSError) as error:
                waited = time.time() - began
                if rospy.is_shutdown() or waited >= LAUNCHER_BUSY_PATIENCE or (
                        waited >= LAUNCHER_PATIENCE and master_refuses()):
                    raise
                rospy.logwarn(f"bite: the behaviour launcher cannot start yet ({error}); "
                              "trying again")
                time.sleep(1.0)

    def _node(self, name: str, args: str) -> roslaunch.core.Node:
        return roslaunch.core.Node(self.package, "BehaviorLauncher.py", name=name,
                                   namespace=robot_namespace(self.robot), args=args,
                                   output=self.output,
                                   env_args=[("BITE_PARENT_PID", str(os.getpid())),
                                             ("BITE_STOP_GRACE", f"{self.grace:g}"),
                                             (crashnote.ENV, self.crash_dir)])

    def _launch_standby(self) -> None:
        self._counter += 1
        name = f"standby_{self._counter}"
        # before the launcher subscribes to it, in the namespace it is launched in
        control = _Control(self.writer, robot_name(self.robot, name))
        process = self._launch.launch(self._node(name, f"{shlex.quote(self.robot)} "
                                                       f"--standby {name}"))
        with self._lock:
            self._standbys[name] = (process, control)

    def _on_older_launcher(self, msg: String) -> None:
        """A launcher announced itself on bite/standby, as copies of BehaviorBase.py
        older than this BITE do: it waits on a topic nobody publishes any more."""
        with self._lock:
            if msg.data not in self._standbys or not self.prestart:
                return
            self.prestart = 0                      # none of them would ever start
            self._refills.clear()
        rospy.logerr("bite: pre-started launcher %s runs an older BehaviorBase.py (package "
                     "%s); copy bite's src/BehaviorBase.py into that package again. "
                     "Starting behaviours without pre-started launchers.", msg.data,
                     self.package)

    def _take_standby(self) -> Optional[Tuple[object, _Control]]:
        """The oldest launcher that is ready: one subscribes to its control topic as the
        last step of its preparation, so a connection there means it is ready (no
        announcement of its own to register, receive, and unregister again)."""
        if not self.prestart:
            return None
        with self._lock:
            for name, (process, control) in self._standbys.items():
                if process.is_alive() and control.publication.get_num_connections() > 0:
                    del self._standbys[name]
                    return process, control
        return None

    def start(self, entry: Entry, behavior: str) -> None:
        """Spawn BehaviorLauncher.py for the entry (a restart replaces an ended one)."""
        if entry.ident in self._running:
            self._kill(self._running[entry.ident])
            self._forget(entry.ident)
        standby = self._take_standby()
        if standby is not None:
            process, control = standby
            control.send("\t".join(("assign", entry.ident, behavior, entry.params,
                                     ",".join(entry.team), entry.node)))
            self._running[entry.ident] = _Running(entry, process, control=control)
            self._refills.append(time.monotonic() + REFILL_DELAY)
            return
        args = " ".join(shlex.quote(a) for a in (
            self.robot, behavior, entry.params, "--entry", entry.ident,
            "--team", ",".join(entry.team), "--node", entry.node))
        process = self._launch.launch(self._node(node_name(entry), args))
        self._running[entry.ident] = _Running(entry, process)

    def stop(self, entry: Entry) -> None:
        """Ask the entry's process to end; it is killed if still alive after the grace."""
        running = self._running.get(entry.ident)
        if running is None or running.stop_deadline:
            return
        running.stop_deadline = time.monotonic() + self.grace
        if running.control is not None:
            running.control.send("terminate")
            return
        self._terminated.append(entry.ident)
        self._terminate_pub.publish(String(data=" ".join(self._terminated)))

    def refill(self, quiet: bool) -> None:
        """Start one due replacement launcher, if the robot is `quiet` (not deciding)."""
        now = time.monotonic()
        if not (quiet and self._refills and self._refills[0] <= now):
            return
        self._refills.popleft()
        self._refills = deque(max(t, now + REFILL_SPACING) for t in self._refills)
        self._launch_standby()

    def refilling(self) -> bool:
        return bool(self._refills)

    def poll(self) -> List[Tuple[str, int, Optional[CrashNote]]]:
        """Processes that ended by themselves since the last poll: (entry id, exit code,
        the exception it crashed with, if it left a note). Also kills stopped processes
        whose grace period is over (see `killed`)."""
        ended = []
        now = time.monotonic()
        with self._lock:
            dead = [n for n, (p, _c) in self._standbys.items() if not p.is_alive()]
            for name in dead:
                self._standbys.pop(name)[1].close()
        for name in dead:
            self._standby_failures += 1
            if self._standby_failures <= 3:
                rospy.logwarn("bite: pre-started launcher %s ended; starting another", name)
                self._refills.append(now)
            elif self._standby_failures == 4:
                rospy.logerr("bite: pre-started launchers keep ending; starting behaviours "
                             "the ordinary way from now on")
        for ident, running in list(self._running.items()):
            alive = running.process.is_alive()
            if running.stop_deadline:
                if not alive:
                    self._forget(ident)
                elif now >= running.stop_deadline:
                    why = self._why_still_alive(running)
                    rospy.logwarn("bite: behaviour %s %s; killing it", running.entry.node, why)
                    self._kill(running)
                    self._forget(ident)
                    self.killed.append((running.entry, why))
            elif not alive:
                code = running.process.exit_code
                pid = getattr(running.process, "pid", None)
                note = crashnote.take(self.crash_dir, pid) if isinstance(pid, int) else None
                ended.append((ident, -1 if code is None else int(code), note))
                self._forget(ident)
        return ended

    def _why_still_alive(self, running: _Running) -> str:
        """Why a stopped process outlived its grace: it was listening for the stop
        message, or it could not have heard it, as it had not yet subscribed to its stop
        topic (a process still starting: across a lossy link its registration with the
        master can take longer than the grace). A pre-started launcher subscribes to its
        control topic before it is used, so it always could."""
        if running.control is None:
            name = robot_namespace(self.robot) + node_name(running.entry)
            connections = getattr(self._terminate_pub.publisher.impl, "connections", ())
            if not any(getattr(c, "endpoint_id", None) == name for c in list(connections)):
                return (f"was still starting (not yet listening for its stop message) "
                        f"{self.grace:g} s after its stop")
        # it listened: it ignored the stop, or its end took longer (a process's shutdown
        # unregisters its topics with the master, across the link where that is slow)
        return f"did not end within {self.grace:g} s of its stop message (it was listening)"

    def _forget(self, ident: str) -> None:
        """The entry's process is gone: so is its control topic, if it had one."""
        running = self._running.pop(ident)
        if running.control is not None:
            running.control.close()

    def pending(self) -> int:
        """Processes still alive (running, or stopping within their grace period)."""
        return len(self._running)

    def shutdown(self) -> None:
        """Stop every process: terminate message, grace period, then SIGKILL."""
        for running in list(self._running.values()):
            self.stop(running.entry)
        deadline = time.monotonic() + self.grace
        while self._running and time.monotonic() < deadline:
            self.poll()
            time.sleep(0.02)
        for running in list(self._running.values()):
            self._kill(running)
        self._running.clear()
        with self._lock:
            standbys = [process for process, _control in self._standbys.values()]
            self._standbys.clear()
        for process in standbys:
            self._kill(_Running(Entry("", "", ()), process))
        try:
            self._launch.stop()
        except Exception:  # noqa: BLE001 - shutting down; nothing left to save
            pass
        shutil.rmtree(self.crash_dir, ignore_errors=True)

    @staticmethod
    def _kill(running: _Running) -> None:
        pid = getattr(running.process, "pid", -1)
        if isinstance(pid, int) and pid > 0 and running.process.is_alive():
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        try:
            running.process.stop()
        except Exception:  # noqa: BLE001 - already dead
            pass
