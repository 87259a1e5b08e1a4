"""The main node of one robot: the engine on ROS (docs/algorithm.md, lines 1-18, 26-44).

One thread owns the engine: every callback only puts an item on a queue, and the main
loop takes items, feeds the engine and carries out its actions. The loop waits on the
queue until the engine's next deadline, never a fixed sleep, so a decision is taken the
moment its last READY or fact arrives.
"""
from __future__ import annotations

import functools
import logging
import os
import queue
import signal
import subprocess
import threading
import time
import xmlrpc.client
from typing import Callable, List, Optional, Sequence, Tuple

import roslib.packages
import rospy
from bite.msg import FactList, Status
from std_msgs.msg import String, UInt32

from bite.team import causes
from bite.team.actions import carry_out
from bite.team.auth import Authenticator
from bite.engine import Engine
from bite.team.messages import (ENGINE_KINDS, FACT, CallAllocate, CallVote,
                           Counters, EngineEvent, Halt, Inform, Send, StartEntry, StopEntry,
                           TeamMsg)
from bite.plan.model import Plan
from bite.knowledge.stackfeed import StackFeed, StatusView, status_view
from bite.ros.link.channel import TeamChannel, datagrams
from bite.ros.convert import event_to_ros, fact_to_ros, facts_from_ros, stack_to_ros
from bite.ros.link.counters import counters_to_ros
from bite.ros.nodes.kb_node import LINGER as KB_LINGER, KnowledgeBaseNode
from bite.ros.nodes.methods import MethodCaller
from bite.ros.nodes.services_node import serve_in_main_node
from bite.ros.link.writer import Writer
from bite.ros.link.master_watch import MasterWatch
from bite.ros.link.reregister import FIRST_MASTER, register_again
from bite.ros.names import robot_name
from bite.ros.nodes.kb_handover import TOPIC as RELAY_TOPIC, KnowledgeHandover
from bite.ros.nodes.robottopics import RobotTopics
from bite.ros.settings import RobotSettings
from bite.ros.process.spawner import Spawner
from bite.ros.nodes.steplog import StepLog
from bite.ros.link.team_links import TeamLinks
from bite.team.eventkinds import (DECISION, DETAIL_SHOWN, DISAGREEMENT, ENTRY_KINDS, FAILURE,
                                  MASTER_BACK, MASTER_LOST, STOP)

POLL = 0.5          # how often behaviour processes are checked for exits
COUNTERS_PERIOD = 2.0
LINGER = 5.0        # after Halt, at most this long answering teammates' late READYs
LOG_HOLD = 1.0      # a log line waits at most this long for its transition's next one
DRAIN_BUDGET = 0.5  # at most this long taking in what arrived before a tick


class LauncherError(Exception):
    """The package's BehaviorLauncher.py is missing or does not register a behaviour."""


def registered_behaviors(package: str) -> List[str]:
    """Ask the package's own BehaviorLauncher.py which behaviours it registers."""
    paths = roslib.packages.find_node(package, "BehaviorLauncher.py")
    if not paths:
        raise LauncherError(f"package '{package}' has no executable BehaviorLauncher.py; "
                            "copy it from bite's src/ into your package's src/ and "
                            "chmod +x it")
    try:
        done = subprocess.run([paths[0], "--list"], capture_output=True, text=True,
                              timeout=30, check=False)
    except (OSError, subprocess.TimeoutExpired) as error:
        raise LauncherError(f"{paths[0]} --list failed: {error}") from None
    if done.returncode != 0:
        raise LauncherError(f"{paths[0]} --list failed: {done.stderr.strip()[-500:]}")
    return done.stdout.split()


def check_registry(plan: Plan, package: str, plan_file: str) -> None:
    known = set(registered_behaviors(package))
    missing = sorted(plan.behaviors() - known)
    if missing:
        where = ", ".join(f"{plan_file}:{n.line} node '{n.name}'" for n in
                          plan.nodes.values() if n.behavior in missing)
        raise LauncherError(f"behaviour(s) {missing} ({where}) are not registered in "
                            f"{package}'s BehaviorLauncher.py (it knows {sorted(known)}); "
                            "add them to its BEHAVIORS registry or fix behaviorName")


def drain(items: "queue.Queue[Tuple]", handle: Callable[[Tuple], None],
          budget: float) -> int:
    """Hand `handle` every item already in `items`, in order, until none is left or
    `budget` seconds have gone; how many it handed.

    The main loop takes one item at a time, and one item can take seconds (starting
    three behaviour processes on a loaded machine). Ticking then would judge teammates
    silent whose heartbeats wait in the queue (at 32 robots on two cores, teammates were
    declared silent for 15 s, a failure timeout, and readmitted seconds later). So what
    has arrived is taken in before the tick judges silence; the budget keeps a queue that
    fills faster than it empties from holding this robot's own heartbeats back."""
    began = time.monotonic()
    handed = 0
    while time.monotonic() - began < budget:
        try:
            item = items.get_nowait()
        except queue.Empty:
            break
        handle(item)
        handed += 1
    return handed


def connect_knowledge(settings: RobotSettings, plan: Plan, writer: Writer,
                      to_engine: Callable[[tuple], None]) -> tuple:
    """The robot's knowledge base: in this process (~serve_knowledge, robot.launch),
    handed what it needs by call, or KnowledgeBase.py's node, over the robot's topics.
    (the knowledge base in this process or None, the relay of team messages to it, the
    publisher of informs and the subscriber of changes when it is a node of its own)."""
    name = functools.partial(robot_name, settings.robot)
    if settings.serve_knowledge:
        knowledge = KnowledgeBaseNode(
            settings, plan, lambda facts: to_engine(("facts", tuple(facts))), writer)
        return (knowledge, KnowledgeHandover(writer, settings.robot, local=knowledge.take_team),
                None, None)
    inform_pub = writer.publisher(name("knowledge/inform"), FactList)
    changes_sub = rospy.Subscriber(
        name("knowledge/changes"), FactList,
        lambda m: to_engine(("facts", facts_from_ros(m.facts))),
        queue_size=1000, tcp_nodelay=True)
    return None, KnowledgeHandover(writer, settings.robot, name(RELAY_TOPIC)), inform_pub, \
        changes_sub


class BiteNode:
    """Wires the engine to the team channel, the knowledge base, services and processes."""

    def __init__(self, settings: RobotSettings, plan: Plan) -> None:
        self.settings = settings
        self.plan = plan
        self._handlers = {Send: self._send, StartEntry: self._start, StopEntry: self._stop,
                          CallAllocate: self._call, CallVote: self._call,
                          Inform: self._inform, EngineEvent: self._publish_event,
                          Halt: self._halt}
        config = settings.engine_config()
        # each start of this node has a larger incarnation than the one before, so
        # teammates tell a restarted robot from one heard again (bite.engine)
        self.engine = Engine(settings.robot, plan, settings.team, config, settings.policy(),
                             incarnation=time.time_ns() // 1_000_000)
        self.queue: "queue.Queue[Tuple]" = queue.Queue()
        self.behaviors = {n.name: n.behavior for n in plan.nodes.values()}
        # the robot's own topics go out through one sending thread (bite.ros.link.writer); the
        # team topic keeps rospy's queued publisher (bite.ros.link.channel)
        self.writer = Writer()
        self.topics = RobotTopics(self.writer, settings.robot, settings.serve_knowledge)
        self._masters = FIRST_MASTER
        self.topics.masters.publish(UInt32(data=self._masters))
        auth = Authenticator(settings.key) if settings.key else None
        if auth is None:
            rospy.logwarn("bite: no team key set (~team_key_file or /bite/team_key): team "
                          "messages are not authenticated")
        self.knowledge, self.relay, self.inform_pub, self.changes_sub = connect_knowledge(
            settings, plan, self.writer, self.queue.put)
        self._knowledge_thread: Optional[threading.Thread] = None
        self.channel = TeamChannel(settings.robot, settings.team, settings.team_topic,
                                   self._on_team, Counters(), auth, datagrams(settings))
        # over the topic, the connections rospy does not make again (none over UDP)
        self.links = None if self.channel.subscriber is None else \
            TeamLinks(self.channel.subscriber, self._links_mended)
        self.spawner = Spawner(settings.robot, settings.package, self.writer, settings.grace,
                               settings.behavior_output, settings.prestart)
        local, self._standard_services = None, []
        if settings.serve_standard_methods:
            self._standard_services, local = serve_in_main_node(settings.robot)
        self.methods = MethodCaller(settings.robot, self.queue.put, settings.method_timeout,
                                    local)
        self.master = MasterWatch(rospy.get_name(), self.queue.put)
        self._params = self._own_parameters(settings)
        self._master_lost_at: Optional[float] = None
        self._held_starts: List[StartEntry] = []   # behaviour starts while it is lost
        self.halt: Optional[Halt] = None
        self._halt_time = 0.0
        self._last_status: Optional[StatusView] = None
        self._stack_feed = StackFeed()
        self._next_counters = 0.0
        self._log = StepLog(f"[{settings.robot}]", self._write_log)
        self._install_signal_handlers()

    # ------------------------------------------------------------- running
    @staticmethod
    def _own_parameters(settings: RobotSettings) -> dict:
        """BITE's parameters (read with the settings) and the robot's own, as the launch
        set them: what a new master must be told for behaviours started later to read
        them."""
        trees = {"/bite": dict(settings.team_parameters)} if settings.team_parameters \
            else {}
        namespace = rospy.get_namespace().rstrip("/")
        tree = rospy.get_param(namespace, None) if namespace else None
        if tree is not None:
            trees[namespace] = tree
        return trees

    def _started_before(self) -> bool:
        """Whether this node is a restart within the same launch (roslaunch's respawn):
        the launch process that started it marks the robot's parameter; a new launch
        against the same master is a new mission, not a restart."""
        key = robot_name(self.settings.robot, "bite/launched_by")
        mark = str(os.getppid())
        before = str(rospy.get_param(key, ""))
        rospy.set_param(key, mark)
        if before == mark:
            rospy.logwarn(f"[{self.settings.robot}] started again in the same launch "
                          "(respawn): rejoining the team where it is")
        return before == mark

    def run(self) -> int:
        if self.knowledge is not None:
            self._knowledge_thread = self.knowledge.start_thread()
        else:
            self._wait_for_knowledge_base(10.0)
        self._wait_for_listeners(self.settings.wait_for_listeners, 15.0)
        self._execute(self.engine.start(time.time(), rejoin=self._started_before()))
        next_poll = 0.0
        while not rospy.is_shutdown():
            now = time.time()
            deadline = self.engine.next_deadline()
            busy = self.spawner.pending() or self.spawner.refilling()
            wait = max(0.0, min(deadline, next_poll if busy else now + 1.0) - now)
            try:
                item = self.queue.get(timeout=wait)
            except queue.Empty:
                item = None
            if item is not None:
                self._dispatch(item)
            now = time.time()
            if now >= next_poll:
                next_poll = now + POLL
                if self.halt is None and self.links is not None:
                    self.links.look(now, bool(self._last_status and
                                              self._last_status.failed))
                self.spawner.refill(quiet=not self.engine.deciding())
                for ident, code, crash in self.spawner.poll():
                    self._execute(self.engine.on_behavior_exit(ident, code, now, crash))
                while self.spawner.killed:
                    entry, why = self.spawner.killed.pop(0)
                    self._publish_event(EngineEvent(
                        FAILURE, entry.node, self.behaviors.get(entry.node, ""), entry.team,
                        entry.params, entry.ident, f"behaviour {why}; its process was killed",
                        causes.BEHAVIOUR_KILLED))
            if self._master_lost_at is not None and self.halt is None and \
                    now - self._master_lost_at > self.settings.master_timeout:
                self._held_starts.clear()
                self._execute(self.engine.on_abandon("ROS master lost", causes.MASTER_LOST,
                                                       now))
            if now >= deadline:
                drain(self.queue, self._dispatch, DRAIN_BUDGET)
                self._execute(self.engine.on_tick(time.time()))
            self._log.flush_before(time.monotonic() - LOG_HOLD)
            if now >= self._next_counters:
                self._next_counters = now + COUNTERS_PERIOD
                self._publish_counters()
            if self.halt is not None and self.spawner.pending() == 0 and \
                    (self.engine.peers_done() or now - self._halt_time > LINGER):
                break
        self._log.flush_before(float("inf"))
        self.spawner.shutdown()
        if self._knowledge_thread is not None:
            # it answers teammates' late requests for a moment after the halt (kb_node)
            self._knowledge_thread.join(KB_LINGER + 1.0)
        self._publish_counters()
        self.writer.flush(2.0)
        if self.halt is None:
            return 1
        return 0 if self.halt.ok else 1

    def _wait_for_knowledge_base(self, timeout: float) -> None:
        deadline = time.time() + timeout
        while not rospy.is_shutdown() and time.time() < deadline:
            if self.inform_pub.get_num_connections() > 0 and \
                    self.changes_sub.get_num_connections() > 0 and self.relay.connected():
                return
            time.sleep(0.01)
        rospy.logwarn("bite: no knowledge base connected after %.0f s; start "
                      "KnowledgeBase.py for robot %s", timeout, self.settings.robot)

    def _wait_for_listeners(self, count: int, timeout: float) -> None:
        """Hold the start until `count` nodes listen to bite/events (a recorder, a
        monitor), so a recorded run contains its very first decision."""
        deadline = time.time() + timeout
        while count > 0 and not rospy.is_shutdown() and time.time() < deadline:
            if self.topics.events.get_num_connections() >= count:
                return
            time.sleep(0.01)
        if count > 0 and self.topics.events.get_num_connections() < count:
            rospy.logwarn("bite: only %d of %d expected listeners on bite/events after "
                          "%.0f s; starting anyway", self.topics.events.get_num_connections(),
                          count, timeout)

    def _on_team(self, msg: TeamMsg) -> None:
        """An accepted team message (a receiving thread): the knowledge base takes what
        it needs, the engine the main nodes' messages and the FACTs (their condition
        facts); a DIGEST, ACK or NACK is only the knowledge bases' business (only a
        main node's own messages show it alive: bite.engine), so it does not wake the
        main loop."""
        if msg.kind in ENGINE_KINDS or msg.kind == FACT:
            # the engine first: its READY is what the team waits for, and the knowledge
            # base's share (which may wake its thread and the sending one) can follow.
            # KnowledgeBase.py in its own process takes the two feeds in either order.
            self.queue.put(("msg", msg))
        self.relay.offer(msg)

    def _dispatch(self, item: Tuple) -> None:
        now = time.time()
        kind = item[0]
        if kind == "msg":
            self._execute(self.engine.on_message(item[1], now))
        elif kind == "facts":
            for fact in item[1]:
                self._execute(self.engine.on_fact(fact, now))
        elif kind == "allocate":
            _k, request, node, team, params = item
            self._execute(self.engine.on_allocate_answer(request, node, team, params, now))
        elif kind == "vote":
            _k, request, node, params = item
            self._execute(self.engine.on_vote_answer(request, node, params, now))
        elif kind == "method_error":
            self._execute(self.engine.on_method_error(item[1], item[2], now))
        elif kind == "master":
            self._on_master(item[1], item[2])

    def _on_master(self, up: bool, when: float) -> None:
        """The master went away or came back (bite.ros.link.master_watch)."""
        uri = self.master.uri
        if not up:
            self._master_lost_at = when
            self._publish_event(EngineEvent(
                MASTER_LOST, team=(self.settings.robot,),
                detail=f"the ROS master at {uri} does not answer; what is connected goes "
                       f"on, behaviour starts wait; the robot halts if it is not back "
                       f"within {self.settings.master_timeout:g} s"))
            return
        detail = f"the ROS master at {uri} answers again"
        if self.halt is not None:
            return        # halted: it unregisters as it ends, nothing to tell anyone
        if not self.master.knows_us():
            # A new master knows nothing registered before, nor the parameters: tell it
            # again, then the robot's other processes (bite.ros.link.reregister)
            try:
                count = register_again(self._params)
            except (OSError, xmlrpc.client.Error, ValueError) as error:
                rospy.logwarn(f"bite: cannot register with the new ROS master: {error}")
                return          # still lost; the watch says when it answers again
            self._masters += 1
            self.topics.masters.publish(UInt32(data=self._masters))
            detail = (f"a new ROS master answers at {uri}: registered {count} topics and "
                      f"services and {len(self._params)} parameter trees again")
        self._master_lost_at = None
        self._publish_event(EngineEvent(MASTER_BACK, team=(self.settings.robot,),
                                        detail=detail))
        held, self._held_starts = self._held_starts, []
        for action in held:
            self._start(action)

    def _links_mended(self, missing: List[str]) -> None:
        """The master listed team publishers this node had no connection to (a thread
        of bite.ros.link.team_links): say so, once each time."""
        rospy.logwarn(f"[{self.settings.robot}] bite: connecting to {len(missing)} team "
                      f"topic publisher(s) the master lists and this robot had no "
                      f"connection to: {', '.join(missing)}")

    def _publish_counters(self) -> None:
        """The engine's counts (its thread's alone) and the channel's (counted by rospy's
        receiving threads, under the channel's lock), added up."""
        self.topics.counters.publish(counters_to_ros(
            self.settings.robot, "bite", self.engine.counters.plus(self.channel.counted())))

    def _execute(self, actions: Sequence[object]) -> None:
        with self._log.step(deciding=self._deciding):
            carry_out(self._handlers, actions, "BITE.py")
            self._publish_status()

    def _deciding(self) -> bool:
        """At a barrier (collecting READYs, or waiting for its method's answer): the
        log lines wait for the decision's."""
        return self.engine.deciding()

    def _send(self, action: Send) -> None:
        self.channel.send(action.msg)

    def _stop(self, action: StopEntry) -> None:
        self._held_starts = [s for s in self._held_starts
                             if s.entry.ident != action.entry.ident]
        self.spawner.stop(action.entry)

    def _call(self, action: object) -> None:
        self.methods.call(action)

    def _inform(self, action: Inform) -> None:
        if self.knowledge is not None:
            self.knowledge.take_inform(action.facts)
        else:
            self.inform_pub.publish(FactList(facts=[fact_to_ros(f) for f in action.facts]))

    def _halt(self, action: Halt) -> None:
        self.halt = action
        self._halt_time = time.time()
        self.topics.halted.publish(String(data=action.reason))

    def _start(self, action: StartEntry) -> None:
        if self._master_lost_at is not None:
            # a new process could not register: it would hang, and count as a crash
            self._held_starts.append(action)
            return
        # the knowledge base first hears of the entry, then its behaviour attaches to it
        self._publish_status()
        try:
            self.spawner.start(action.entry, action.behavior)
        except Exception as error:  # noqa: BLE001 - roslaunch raises several kinds
            rospy.logerr("bite: could not start %s: %s", action.entry.node, error)
            self._execute(self.engine.on_behavior_exit(action.entry.ident, 127,
                                                       time.time()))

    def _publish_event(self, event: EngineEvent) -> None:
        self.topics.events.publish(event_to_ros(self.settings.robot, event))
        team = ",".join(event.team)
        text = f"{event.kind} {event.node}"
        if event.kind in ENTRY_KINDS and event.node:
            text += f" team=[{team}]" + (f" params={event.params}" if event.params else "")
        # and the log says why an entry stopped, too (a story keeps its STOP lines short)
        if event.detail and (event.kind in DETAIL_SHOWN or event.kind == STOP):
            text += f" ({event.detail})"
        # A DECISION line only at debug level: the START line of the same entry follows
        # it with the same node, team and params. The lines of a transition go out as
        # one (bite.ros.nodes.steplog).
        level = {FAILURE: logging.WARNING, DISAGREEMENT: logging.WARNING,
                 MASTER_LOST: logging.WARNING,
                 DECISION: logging.DEBUG}.get(event.kind, logging.INFO)
        self._log.line(level, text, time.monotonic())

    def _write_log(self, level: int, line: str) -> None:
        """A rospy log line costs about 0.15 ms of CPU alone (console, log file, /rosout
        and the rosout node's share), several times that on busy cores: written by the
        sending thread, after what was sent before it, not by the engine's thread."""
        log = {logging.DEBUG: rospy.logdebug, logging.WARNING: rospy.logwarn}.get(
            level, rospy.loginfo)
        self.writer.call(functools.partial(log, line))

    def _publish_status(self) -> None:
        view = status_view(self.engine)
        if view == self._last_status:
            return
        self._last_status = view
        status = Status(
            stamp=rospy.Time.now(), robot=self.settings.robot, phase=view.phase,
            stack=stack_to_ros(view.stack, view.running, self.behaviors),
            barrier=view.barrier, waiting_for=list(view.waiting_for),
            failed=list(view.failed))
        self.topics.status.publish(status)
        # the knowledge base reads the same status, when bite.knowledge.stackfeed says it needs it
        if self._stack_feed.news(view) is not None:
            if self.knowledge is not None:
                self.knowledge.take_stack(status)
            else:
                self.topics.stack.publish(status)

    # ------------------------------------------------------------- signals
    def _install_signal_handlers(self) -> None:
        """SIGINT/SIGTERM end the behaviour processes quickly, then chain to roslaunch's
        and rospy's handlers (roslaunch's own shutdown would wait 15 s per process)."""
        previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

        def handler(signum: int, frame: object) -> None:
            self.spawner.shutdown()
            chained = previous.get(signum)
            if callable(chained):
                chained(signum, frame)
            rospy.signal_shutdown(f"signal {signum}")

        for sig in previous:
            signal.signal(sig, handler)

