"""The behaviour process on ROS: the host that runs one BehaviorBase subclass for BITE.

Your package's `src/BehaviorBase.py` is a few lines that import this module, so the
machinery (the launcher protocol, deliveries, teardown) comes with the bite package and
an upgrade of bite never asks you to copy a file again. The class itself and its
lifecycle are in bite.behaviorbase; this module is what its framework methods reach on
ROS: the knowledge base's services, rospy's clock, log and parameters.

Threads: ``__init__`` and ``run()`` on the main thread, ``onReceive`` on the delivery
thread, ``onTerminate`` on the terminate thread. After ``onTerminate`` returns the
process ends (0.3 s later, at most a quarter of BITE's stop grace period); one still
busy after BITE's grace period is killed, so long loops should check ``isStopped()``. It
ends at once once rospy is shut down (``os._exit``, after flushing its output and logs),
not through the interpreter's own exit, which waited on rospy's threads for seconds
under load and made stops count as ignored: stop what the behaviour drives in
``onTerminate``, not in ``atexit`` handlers.
"""
from __future__ import annotations

import argparse
import logging
import os
import queue
import select
import signal
import sys
import threading
import time
import traceback
from typing import Dict, List, Optional, Sequence, Set, Tuple

import bite.ros  # noqa: F401  (before rospy: it imports without numpy, bite.ros.process.lean)
import rospy
from std_msgs.msg import String

from bite.behaviors import crashnote
from bite.behaviorbase import ADOPTERS, BehaviorBase, is_news
from bite.behaviors.load import load
from bite.msg import Delivery
from bite.srv import Attach, Broadcast, GetKnowledge, Update
from bite.ros.link.reregister import follow_main_node
from bite.ros.link.sockets import tune_this_process

EXIT_GRACE = 1.0   # after onTerminate, how long run() may take to return
TEARDOWN_DELAY = 0.3   # from the entry's end to the process's teardown (see _Process.run)


def _teardown_delay() -> float:
    """TEARDOWN_DELAY, but at most a quarter of the stop grace period BITE.py gives this
    process (it names it in BITE_STOP_GRACE): the delay must never make a stop count as
    ignored."""
    try:
        grace = float(os.environ.get("BITE_STOP_GRACE", "") or "inf")
    except ValueError:
        grace = float("inf")
    return max(0.0, min(TEARDOWN_DELAY, grace / 4))


class _Service:
    """A persistent connection to one of the knowledge base's services that is made
    again when the knowledge base was restarted (roslaunch's respawn): the old one is
    dead, the call fails with a transport error, and is made once more on a new one. An
    error the service itself answered (an empty key) is the caller's."""

    PATIENCE = 10.0   # seconds a restarted knowledge base may take to serve again

    def __init__(self, name: str, kind: type) -> None:
        self.name, self.kind = name, kind
        self.proxy = rospy.ServiceProxy(name, kind, persistent=True)

    def __call__(self, *args: object) -> object:
        try:
            return self.proxy(*args)
        except rospy.ServiceException as error:
            if "responded with an error" in str(error) or rospy.is_shutdown():
                raise
        self.proxy.close()
        rospy.wait_for_service(self.name, timeout=self.PATIENCE)
        self.proxy = rospy.ServiceProxy(self.name, self.kind, persistent=True)
        return self.proxy(*args)


class _Process:
    """Everything of one behaviour process that does not depend on its assignment, so a
    pre-started launcher can have it ready before it knows what it will run."""

    def __init__(self, standby: bool = False) -> None:
        self.behavior: Optional[BehaviorBase] = None
        self.assignment: Tuple[str, List[str], str] = ("", [], "")
        self.time_scale = float(rospy.get_param("/bite/time_scale", 1.0)) or 1.0
        rospy.wait_for_service("knowledge/update", timeout=30.0)
        self.get_service = _Service("knowledge/get", GetKnowledge)
        self.update_service = _Service("knowledge/update", Update)
        self.broadcast_service: Optional[_Service] = None
        rospy.wait_for_service("knowledge/attach", timeout=30.0)
        self.attach = _Service("knowledge/attach", Attach)
        if standby:
            self._connect()
        self.deliveries = _Deliveries(self)
        self.terminator = _Terminator(self)
        rospy.Subscriber("knowledge/deliveries", Delivery, self.deliveries.live,
                         queue_size=10000, tcp_nodelay=True)
        if not standby:
            # (a pre-started launcher hears its stop on its own control topic: _standby)
            rospy.Subscriber("bite/terminate", String, self.terminator.on_message,
                             queue_size=10)
        _PARENT_GONE.append(lambda: self.terminator.terminate("the BITE node is gone"))
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_a: threading.Thread(
                target=self.terminator.terminate, args=("signal",), daemon=True).start())

    def _connect(self) -> None:
        """Open the three knowledge-base connections now, with calls that change
        nothing: a persistent proxy otherwise connects at its first call, which asks the
        master and makes the knowledge base accept a connection, at the very moment the
        entry starts and the whole team is busy with the transition."""
        self.attach("")         # the backlog of no entry: empty
        self.get_service("")    # the value of no key
        try:
            self.update_service("", "")  # refused (an empty key), once connected
        except rospy.ServiceException:
            pass

    def assign(self, entry: str, team: Sequence[str], node: str) -> None:
        """The entry this process runs, known before its behaviour is constructed."""
        self.assignment = (entry, list(team), node)
        ADOPTERS.append(self.adopt)

    def adopt(self, behavior: BehaviorBase) -> None:
        """`behavior` is being constructed in this process: give it its entry and make
        this process its host, so its own __init__ may use the knowledge base."""
        entry, team, node = self.assignment
        behavior._adopted(self, entry, node, team)
        self.behavior = behavior

    # ------------------------------------ the host of its behaviour (BehaviorHost)
    def get(self, key: str) -> str:
        return str(self.get_service(key).value)

    def update(self, key: str, value: str) -> None:
        self.update_service(key, value)

    def broadcast(self, key: str, value: str, to: List[str]) -> None:
        if self.broadcast_service is None:
            self.broadcast_service = _Service("knowledge/broadcast", Broadcast)
        self.broadcast_service(key, value, to)

    def sleep(self, behavior: BehaviorBase, seconds: float) -> bool:
        return not behavior._stopped.wait(seconds / self.time_scale)

    def log(self, behavior: BehaviorBase, text: str) -> None:
        rospy.loginfo("[%s %s] %s", behavior.robotName, behavior.behaviorName, text)

    def param(self, name: str, default: object) -> object:
        return rospy.get_param(name, default)

    def run(self, behavior: BehaviorBase) -> int:
        if self.behavior is not behavior:
            self.adopt(behavior)
        self.terminator.check_pending()
        self.deliveries.start(self.attach(behavior.entry).facts)
        try:
            if not behavior.isStopped():
                behavior.run()
        except Exception as error:  # noqa: BLE001 - a crash is reported (bite.behaviors.crashnote)
            if not behavior.isStopped():
                _crashed(behavior, "run()", error)
        self.terminator.run_returned.set()
        self.terminator.done.wait()
        # The entry is over; the process's teardown (unregistering every topic from the
        # master, the interpreter's exit) waits a moment, for the team is deciding what
        # comes next right now and that work would take CPU from it (a third of the
        # 8-robot decision time in bench/). A lower priority is no answer: starved under
        # load, the teardown overran BITE's grace period and the stop counted as ignored.
        time.sleep(_teardown_delay())
        rospy.signal_shutdown("stopped by BITE")
        _exit_now(0)
        return 0


def _exit_now(code: int) -> None:
    """End the process now, its output and logs flushed (see the module's docstring)."""
    sys.stdout.flush()
    sys.stderr.flush()
    logging.shutdown()
    os._exit(code)


def _crash(robot: str, name: str, where: str, error: BaseException) -> None:
    """End the process with exit code 1 for an exception of the user's code: the
    traceback to this process's log (and rosout, once ROS is up), the note that tells
    BITE.py the exception (bite.behaviors.crashnote)."""
    note = crashnote.CrashNote(crashnote.summary(error), where, crashnote.own_log())
    crashnote.write(os.environ.get(crashnote.ENV, ""), note)
    text = "".join(traceback.format_exception(type(error), error, error.__traceback__))
    if note.log or not rospy.core.is_initialized():
        # the log file the note names holds the traceback (rospy's errors go to stderr)
        print(f"[{robot} {name}] crashed{note.place()}:\n{text}", flush=True)
    if rospy.core.is_initialized():
        rospy.logerr("[%s %s] crashed%s:\n%s", robot, name, note.place(), text)
        rospy.signal_shutdown("behaviour crashed")
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(1)


def _crashed(behavior: BehaviorBase, where: str, error: BaseException) -> None:
    _crash(behavior.robotName, behavior.behaviorName, where, error)


class _Deliveries:
    """Feeds onReceive in order, each fact version once: backlog first, then live ones."""

    def __init__(self, process: _Process) -> None:
        self.process = process
        self.queue: "queue.Queue[Optional[Tuple[str, str, str, int]]]" = queue.Queue()
        self.early: List[Tuple[str, str, str, int]] = []
        self.attached = False
        self.lock = threading.Lock()
        self.seen: Set[Tuple[str, int]] = set()

    def live(self, msg: Delivery) -> None:
        behavior = self.process.behavior
        if behavior is None or behavior.entry not in msg.entries:
            return
        item = (msg.fact.key, msg.fact.value, msg.fact.origin, int(msg.fact.clock))
        with self.lock:
            if not self.attached:
                self.early.append(item)
                return
        self.queue.put(item)

    def start(self, backlog: Sequence[object]) -> None:
        with self.lock:
            for fact in backlog:
                self.queue.put((fact.key, fact.value, fact.origin, int(fact.clock)))
            for item in self.early:
                self.queue.put(item)
            self.early.clear()
            self.attached = True
        threading.Thread(target=self._loop, daemon=True).start()

    def _loop(self) -> None:
        behavior = self.process.behavior
        assert behavior is not None
        while not behavior.isStopped():
            item = self.queue.get()           # the terminator puts None to wake us
            if item is None or behavior.isStopped():
                continue
            key, value, origin, clock = item
            if (origin, clock) in self.seen:
                continue
            self.seen.add((origin, clock))
            if not is_news(behavior, key, value, origin):
                continue
            try:
                behavior.onReceive(key, value)
            except Exception as error:  # noqa: BLE001 - reported (bite.behaviors.crashnote)
                if not behavior.isStopped():
                    _crashed(behavior, "onReceive()", error)


class _Terminator:
    """Ends the process once: on the terminate message, a signal, or the BITE node gone."""

    def __init__(self, process: _Process) -> None:
        self.process = process
        self.run_returned = threading.Event()
        self.done = threading.Event()
        self.lock = threading.Lock()
        self.stopped_entries: Set[str] = set()
        self.unassigned_stop = False

    def on_message(self, msg: String) -> None:
        with self.lock:
            self.stopped_entries = set(msg.data.split())
        behavior = self.process.behavior
        if behavior is not None and behavior.entry in self.stopped_entries:
            self.terminate("stopped by BITE")

    def check_pending(self) -> None:
        """A stop that came while the process was being assigned still counts."""
        behavior = self.process.behavior
        if self.unassigned_stop or (behavior is not None and
                                    behavior.entry in self.stopped_entries):
            self.terminate("stopped by BITE")

    def terminate(self, why: str) -> None:
        behavior = self.process.behavior
        if behavior is None:
            # not assigned yet (a pre-started launcher): nothing to stop but ourselves
            self.unassigned_stop = True
            if why != "stopped by BITE":
                rospy.signal_shutdown(why)
                os._exit(0)
            return
        with self.lock:
            if behavior._stopped.is_set():
                return
            behavior._stopped.set()
        self.process.deliveries.queue.put(None)
        try:
            behavior.onTerminate()
        except Exception:  # noqa: BLE001 - still end the process
            rospy.logerr("[%s %s] onTerminate() failed:\n%s", behavior.robotName,
                         behavior.behaviorName, traceback.format_exc())
        self.done.set()
        if not self.run_returned.wait(EXIT_GRACE):
            rospy.signal_shutdown(why)
            sys.stdout.flush()
            os._exit(0)


_PARENT_GONE: List = []   # what to do when the BITE node that started us is gone


def _watch_parent() -> None:
    """A behaviour never outlives its robot's BITE node, even one killed with SIGKILL:
    when the parent process changes, terminate (or, before that is possible, just end)."""
    # The spawner names itself: a parent that died before we got here is noticed too.
    parent = int(os.environ.get("BITE_PARENT_PID", "0") or 0) or os.getppid()
    try:
        handle = os.pidfd_open(parent)      # novermin (3.9+; 3.8: AttributeError below)
        if os.getppid() == parent:
            select.select([handle], [], [])
    except ProcessLookupError:
        pass                                # already gone
    except (AttributeError, OSError):       # no pidfd here (old kernel): look 4 times a second
        while os.getppid() == parent:
            time.sleep(0.25)
    if _PARENT_GONE:
        _PARENT_GONE[-1]()
    os._exit(0)


def _load(registry: Dict[str, str], name: str, robot: str) -> type:
    """The behaviour's class; one that cannot be imported is a crash like any other, so
    BITE.py restarts it per its policy and says why (bite.behaviors.load)."""
    try:
        return load(registry, name, _FOLDER[0])
    except Exception as error:  # noqa: BLE001 - reported (bite.behaviors.crashnote)
        _crash(robot, name, "import", error)
        raise


_FOLDER = [""]   # the launcher's folder, where its behaviours' modules are


def _standby(registry: Dict[str, str], robot: str, name: str) -> int:
    """A pre-started launcher: connect everything, then subscribe to our own
    `<name>/control` topic, which BITE.py takes as our readiness. It brings the
    assignment, later the stop (one line each, the latched message holding them all)."""
    for behavior_name in registry:              # import every behaviour's module now;
        try:                                    # one that fails crashes when assigned
            load(registry, behavior_name, _FOLDER[0])
        except Exception:  # noqa: BLE001 - reported by _construct, for its entry
            pass
    tune_this_process()     # (bite.ros.link.sockets)
    rospy.init_node("behavior", disable_signals=True)
    follow_main_node(robot)
    process = _Process(standby=True)
    assigned: Dict[str, List[str]] = {}
    ready = threading.Event()

    def on_control(msg: String) -> None:
        for line in msg.data.splitlines():
            fields = line.split("\t")
            if fields[0] == "assign" and len(fields) == 6 and not ready.is_set():
                assigned["fields"] = fields
                ready.set()
            elif fields[0] == "terminate":
                process.terminator.terminate("stopped by BITE")
    rospy.Subscriber(f"{name}/control", String, on_control, queue_size=10)   # ready
    while not ready.wait(0.5):
        if rospy.is_shutdown() or process.terminator.unassigned_stop:
            return 0
    _name, entry, behavior_name, params, team, node = assigned["fields"]
    if behavior_name not in registry:
        print(f"BehaviorLauncher.py: behaviour '{behavior_name}' is not registered",
              file=sys.stderr)
        return 2
    process.assign(entry, [t for t in team.split(",") if t], node)
    return process.run(_construct(registry, behavior_name, robot, params))


def _construct(registry: Dict[str, str], name: str, robot: str, params: str
               ) -> BehaviorBase:
    """The behaviour object; a crash in the user's __init__ is reported like one in
    run() (traceback in the log, the note, exit code 1), so BITE restarts it per its
    policy."""
    cls = _load(registry, name, robot)
    try:
        return cls(robot, name, params)
    except Exception as error:  # noqa: BLE001 - reported (bite.behaviors.crashnote)
        _crash(robot, name, "__init__()", error)
        raise


def _quiet_interrupts() -> None:
    """Until _Process installs its own handlers, SIGINT or SIGTERM end the process at
    once and quietly: rospy waits in init_node until the master registers it, forever if
    the master is gone, and the run's end must not leave a traceback in every log."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_a: os._exit(0))


def launch(registry: Dict[str, str], argv: Sequence[str]) -> int:
    """BehaviorLauncher.py's work: pick the class from `registry` and run it.

    `registry` maps behaviorName (as in plan.xml) to "module:Class"; modules are imported
    from the launcher's folder only when their behaviour is run, and nothing is eval'ed.
    """
    parser = argparse.ArgumentParser(prog="BehaviorLauncher.py",
                                     description="Run one BITE behaviour process.")
    parser.add_argument("robot", nargs="?")
    parser.add_argument("behavior", nargs="?")
    parser.add_argument("params", nargs="?", default="")
    parser.add_argument("--entry", default="")
    parser.add_argument("--team", default="")
    parser.add_argument("--node", default="")
    parser.add_argument("--standby", metavar="NAME",
                        help="start ready and wait for an assignment on NAME/control")
    parser.add_argument("--list", action="store_true", help="print registered behaviours")
    args = parser.parse_args(rospy.myargv(list(argv))[1:])
    _FOLDER[0] = os.path.dirname(os.path.realpath(argv[0])) if argv else os.getcwd()
    if args.list:
        print("\n".join(sorted(registry)))
        return 0
    _quiet_interrupts()
    if args.robot and args.standby:
        threading.Thread(target=_watch_parent, daemon=True).start()
        return _standby(registry, args.robot, args.standby)
    if not args.robot or not args.behavior:
        parser.print_usage(sys.stderr)
        return 2
    if args.behavior not in registry:
        print(f"BehaviorLauncher.py: behaviour '{args.behavior}' is not registered; known: "
              f"{sorted(registry)}. Add it to BEHAVIORS in BehaviorLauncher.py.",
              file=sys.stderr)
        return 2
    threading.Thread(target=_watch_parent, daemon=True).start()
    _load(registry, args.behavior, args.robot)
    tune_this_process()     # (bite.ros.link.sockets)
    rospy.init_node("behavior", disable_signals=True)
    follow_main_node(args.robot)
    process = _Process()
    process.assign(args.entry, [t for t in args.team.split(",") if t], args.node)
    return process.run(_construct(registry, args.behavior, args.robot, args.params))
