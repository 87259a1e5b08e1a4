"""The knowledge-base node of one robot (lines 21-25 of docs/algorithm.md) on ROS.

Serves the robot's behaviours (`knowledge/get`, `knowledge/update`, `knowledge/attach`,
and the `knowledge/deliveries` stream for their onReceive), feeds the main node the
condition facts its behaviours write (`knowledge/changes`; teammates' ones the main node
reads from the team channel itself), takes the facts the main node collected at
barriers (`knowledge/inform`) and its running entries (`knowledge/stack`), and exchanges fact
versions with teammates: it sends on the team channel and receives what its main node
passes on (`knowledge/team`, see bite.ros.nodes.kb_handover). One lock serialises the core.

The same node lives in BITE.py's process when robot.launch asks for it (`~serve_knowledge`,
bite.ros.nodes.bite_node): the same services and topics for behaviours and users, but the main
node hands it team messages, barrier facts and its stack by call (`take_team`,
`take_inform`, `take_stack`) and it hands the main node its condition facts by call
(`to_engine`), on no topic of their own, and it runs in a thread of that process. A
process of its own held about 23 MiB per robot, and each of those hand-overs was a
publication, a reception and a wake of another process at every decision.
"""
from __future__ import annotations

import functools
import threading
import time
from typing import Callable, Optional, Sequence

import rospy
from bite.msg import Counters as CountersMsg, Delivery, FactList, Status, TeamMessage
from bite.srv import (Attach, AttachResponse, Broadcast, BroadcastResponse, GetKnowledge,
                      GetKnowledgeResponse, Update, UpdateResponse)

from bite.team.actions import carry_out
from bite.team.auth import Authenticator
from bite.knowledge.base import Deliver, KbConfig, KnowledgeBase, ToEngine
from bite.knowledge.facts import TEAM_KEY, Fact
from bite.team.messages import Send, TeamMsg
from bite.plan.model import Plan
from bite.ros.link.channel import TeamChannel, datagrams
from bite.ros.link.reregister import follow_main_node
from bite.ros.nodes import kb_handover
from bite.ros.convert import fact_to_ros, facts_from_ros, team_from_ros
from bite.ros.link.counters import counters_to_ros
from bite.ros.names import original_name, robot_name
from bite.ros.link.writer import Writer
from bite.ros.settings import RobotSettings
from bite.team.stackinfo import StackItem

LINGER = 3.0   # after the robot halted, keep answering NACKs this long


class KnowledgeBaseNode:
    def __init__(self, settings: RobotSettings, plan: Plan,
                 to_engine: Optional[Callable[[Sequence[Fact]], None]] = None,
                 writer: Optional[Writer] = None) -> None:
        """`to_engine` given: in the main node's process, which calls take_team,
        take_inform and take_stack, and is given the condition facts by `to_engine`;
        `writer` then is the main node's sending thread. Otherwise KnowledgeBase.py's
        node, on the robot's topics."""
        self.settings = settings
        self._engine_feed = to_engine     # None: KnowledgeBase.py's node, on topics
        self._handlers = {Send: self._send, Deliver: self._deliver,
                          ToEngine: self._to_engine}
        # a millisecond clock: every start larger than the one before (bite.knowledge.base)
        self.kb = KnowledgeBase(settings.robot, plan, settings.team, settings.policy(),
                                KbConfig(), incarnation=int(time.time() * 1000))
        self.lock = threading.RLock()
        self.wake = threading.Event()
        self._wait_until = 0.0      # when the ticking thread looks again (under the lock)
        self.halted_at: Optional[float] = None
        self.team_known = len(settings.team) > 1
        # one sending thread for the robot's own topics (the main node's, in its process)
        self.writer = writer if writer is not None else Writer()
        name = functools.partial(robot_name, settings.robot)
        self.deliveries_pub = self.writer.publisher(name("knowledge/deliveries"), Delivery)
        self.changes_pub = None if to_engine is not None else self.writer.publisher(
            name("knowledge/changes"), FactList)
        self.counters_pub = self.writer.publisher(name("bite/counters"), CountersMsg)
        auth = Authenticator(settings.key) if settings.key else None
        # sends on the team topic; receives through the main node (bite.ros.nodes.kb_handover)
        self.channel = TeamChannel(settings.robot, settings.team, settings.team_topic,
                                   None, self.kb.counters, auth, datagrams(settings))
        if to_engine is None:
            rospy.Subscriber(name(kb_handover.TOPIC), TeamMessage, self._on_team,
                             queue_size=10000, tcp_nodelay=True)
            rospy.Subscriber(name("knowledge/inform"), FactList,
                             lambda m: self.take_inform(facts_from_ros(m.facts)),
                             queue_size=1000, tcp_nodelay=True)
            rospy.Subscriber(name(kb_handover.STACK_TOPIC), Status, self.take_stack,
                             queue_size=100)
        rospy.Service(name("knowledge/get"), GetKnowledge, self._get)
        rospy.Service(name("knowledge/update"), Update, self._update)
        rospy.Service(name("knowledge/broadcast"), Broadcast,
                      lambda req: BroadcastResponse(clock=self._write(req.key, req.value,
                                                                      req.to)))
        rospy.Service(name("knowledge/attach"), Attach, self._attach)
        # the original's knowledge service, which users' service nodes and tools wait for
        rospy.Service(original_name(settings.robot, "get_knowledge"), GetKnowledge,
                      self._get)

    # ------------------------------------------------------------ callbacks
    def _on_team(self, ros_msg: TeamMessage) -> None:
        """A team message the main node accepted and passed on."""
        try:
            msg = team_from_ros(ros_msg)
        except Exception:  # noqa: BLE001 - counted, never fatal
            with self.lock:
                self.kb.counters.count(self.kb.counters.dropped, "malformed")
            return
        self.take_team(msg)

    def take_team(self, msg: TeamMsg) -> None:
        """A team message the main node accepted, that this knowledge base needs."""
        with self.lock:
            self._execute(self.kb.on_message(msg, time.time()))

    def take_inform(self, facts: Sequence[Fact]) -> None:
        """The facts the main node collected at a barrier."""
        with self.lock:
            self._execute(self.kb.on_inform(facts, time.time()))

    def take_stack(self, msg: Status) -> None:
        """The main node's status, when its settled running entries changed."""
        items = [StackItem(e.node, e.id, tuple(e.team), 0.0) for e in msg.stack if e.running]
        with self.lock:
            if not self.team_known and msg.stack:
                # the root entry is run by the whole starting team
                self.team_known = True
                self._execute(self.kb.set_team(msg.stack[0].team, time.time()))
            self._execute(self.kb.on_local_stack(items, time.time(), msg.failed))
            if msg.phase == "HALTED" and self.halted_at is None:
                self.halted_at = time.time()
                self.wake.set()          # its linger starts now

    def _get(self, req: GetKnowledge) -> GetKnowledgeResponse:
        """A key's value ('False' when unknown). `Team`, unless something wrote it, is
        the original knowledge base's: the team of the robot's top running entry,
        comma-separated (the whole team before any runs)."""
        with self.lock:
            if req.key == TEAM_KEY and self.kb.store.believed(TEAM_KEY) is None:
                entries = list(self.kb.local.values())
                team = entries[-1].team if entries else self.kb.team
                return GetKnowledgeResponse(value=",".join(team))
            return GetKnowledgeResponse(value=self.kb.value(req.key))

    def _update(self, req: Update) -> UpdateResponse:
        return UpdateResponse(clock=self._write(req.key, req.value, ()))

    def _write(self, key: str, value: str, to: Sequence[str]) -> int:
        """A behaviour's update, or its broadcast to listed teammates (`to`): the new
        version's clock."""
        if not key:
            raise rospy.ServiceException("update needs a non-empty key")
        with self.lock:
            actions = self.kb.local_update(key, value, time.time(), to)
            clock = self.kb.store.clock
            self._execute(actions)
        return clock

    def _attach(self, req: Attach) -> AttachResponse:
        with self.lock:
            return AttachResponse(facts=[fact_to_ros(f) for f in self.kb.attach(req.entry)])

    # ------------------------------------------------------------ actions
    def _execute(self, actions: Sequence[object]) -> None:
        """Carry out the core's actions (under the lock). The ticking thread is woken
        only when the core now wants it sooner than it was going to look: waking it
        after every message cost a thread hand-over per team message and stack taken,
        on the cores a decision needs (bench/PROFILE.md)."""
        carry_out(self._handlers, actions, "KnowledgeBase.py")
        if self.kb.next_deadline() < self._wait_until:
            self.wake.set()

    def _send(self, action: Send) -> None:
        self.channel.send(action.msg)

    def _deliver(self, action: Deliver) -> None:
        self.deliveries_pub.publish(Delivery(entries=list(action.entries),
                                             fact=fact_to_ros(action.fact)))

    def _to_engine(self, action: ToEngine) -> None:
        if self._engine_feed is not None:
            self._engine_feed((action.fact,))
        else:
            self.changes_pub.publish(FactList(facts=[fact_to_ros(action.fact)]))

    def start_thread(self) -> threading.Thread:
        """In the main node's process: tick the core in a thread of its own (`ticks`),
        which ends as run() does; the main node waits for it before it ends."""
        thread = threading.Thread(target=self.ticks, name="bite-knowledge", daemon=True)
        thread.start()
        return thread

    def run(self) -> int:
        """KnowledgeBase.py: tick the core at its deadlines until the robot halted (plus
        a linger), having registered again whenever the main node did."""
        follow_main_node(self.settings.robot)
        self.ticks()
        self.writer.flush(2.0)
        return 0

    def ticks(self) -> None:
        """Tick the core at its deadlines until the robot halted (plus a linger)."""
        next_counters = 0.0
        while not rospy.is_shutdown():
            now = time.time()
            if now >= next_counters:
                next_counters = now + 2.0
                self.counters_pub.publish(counters_to_ros(self.settings.robot,
                                                          "knowledge_base", self.kb.counters))
            with self.lock:
                self._execute(self.kb.on_tick(now))
                if self.halted_at is not None and now - self.halted_at > LINGER:
                    break
                self._wait_until = min(self.kb.next_deadline(), next_counters)
                if self.halted_at is not None:
                    self._wait_until = min(self._wait_until, self.halted_at + LINGER)
                self.wake.clear()       # under the lock: no wake-up is lost in between
            self.wake.wait(timeout=max(0.005, self._wait_until - time.time()))
