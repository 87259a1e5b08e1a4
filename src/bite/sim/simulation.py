"""N robots in one process: engines and knowledge bases on a faulty, seeded network.

Each robot is an `Engine` plus a `KnowledgeBase` wired the way the ROS nodes are: the engine
hears the team channel and its knowledge base the messages bite.knowledge.feed picks for it, the
knowledge base forwards condition facts to the engine, and the engine informs the knowledge
base of barrier facts and, when bite.knowledge.stackfeed says so, of its running entries. Behaviours
are the BehaviorBase classes a BehaviorLauncher.py registers (the sample's by default), run
by bite.sim.host on the virtual clock. The network delays
(with jitter, hence reordering), drops and duplicates each copy of a message independently;
a link can be cut, or made lossy the way TCP is over a lossy network (late and in order,
never lost: `lossy`), and robots can be killed, paused and restarted. Everything runs on a virtual clock from one seeded random source,
so a seed always gives the same trace.
"""
from __future__ import annotations

import functools
import heapq
import itertools
import random
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

from bite import protocols
from bite.team.actions import carry_out
from bite.engine import Engine, EngineConfig
from bite.knowledge.base import Deliver, KbConfig, KnowledgeBase, ToEngine
from bite.knowledge.feed import KnowledgeFeed
from bite.knowledge.facts import FusePolicy
from bite.team.messages import (CallAllocate, CallVote, EngineEvent, Entry, Halt, Inform, Send,
                           StartEntry, StopEntry, TeamMsg)
from bite.plan.model import Plan
from bite.behaviorbase import BehaviorBase
from bite.sim.host import SimProcess, sample_behaviors
from bite.sim.master import MasterLink
from bite.sim.links import Links, NetConfig
from bite.knowledge.stackfeed import StackFeed, status_view
from bite.team.validate import refusal
from bite.team.eventkinds import DETAIL_SHOWN, ENTRY_KINDS


LINGER = 5.0   # as bite.ros.nodes.bite_node: how long a halted robot still answers teammates


@dataclass(frozen=True)
class TraceLine:
    time: float
    robot: str
    kind: str
    node: str = ""
    team: Tuple[str, ...] = ()
    params: str = ""
    detail: str = ""
    cause: str = ""        # bite.team.causes
    barrier: str = ""
    peer: str = ""         # a DISAGREEMENT's other side

    def __str__(self) -> str:
        team = ",".join(self.team)
        text = f"{self.time:9.3f} {self.robot:>8} {self.kind:<8} {self.node}"
        if self.kind in ENTRY_KINDS:
            text += f" [{team}]" + (f" ({self.params})" if self.params else "")
        if self.detail and self.kind in DETAIL_SHOWN:
            text += f" {self.detail}"
        return text


@dataclass
class SimRobot:
    name: str
    engine: Engine
    kb: KnowledgeBase
    alive: bool = True
    halted: Optional[Halt] = None
    halted_at: float = 0.0
    behaviors: Dict[str, SimProcess] = field(default_factory=dict)   # by entry
    # what its knowledge base is given, by the same rules as on ROS (the main node's
    # relay and its status on knowledge/stack)
    feed: KnowledgeFeed = field(default_factory=lambda: KnowledgeFeed(""))
    stacks: StackFeed = field(default_factory=StackFeed)

    first_started: Optional[float] = None   # when its main node first ran

    def __post_init__(self) -> None:
        self.feed = KnowledgeFeed(self.name)

    def start(self, now: float, rejoin: bool = False) -> List[object]:
        """Its main node starts (again, with `rejoin`): what its engine does first."""
        if self.first_started is None:
            self.first_started = now
        return self.engine.start(now, rejoin=rejoin)


class Simulation:
    """A team of simulated robots running one plan."""

    def __init__(self, plan: Plan, robots: Sequence[str], seed: int = 0,
                 net: NetConfig = NetConfig(), time_scale: float = 1.0,
                 behaviors: Optional[Mapping[str, type]] = None,
                 engine_config: EngineConfig = EngineConfig(),
                 policy: Callable[[], Optional[FusePolicy]] = lambda: None,
                 spawn_delay: Tuple[float, float] = (0.05, 0.3),
                 method_delay: float = 0.001,
                 methods: Optional[Mapping[str, Callable[..., object]]] = None,
                 params: Optional[Mapping[str, object]] = None,
                 master: Optional[MasterLink] = None) -> None:
        """`behaviors`: BehaviorBase classes by behaviour name (default: those of bite's
        own BehaviorLauncher.py); a name missing there runs BehaviorBase itself, which
        does nothing. `params`: global parameters the behaviours read with getParam,
        beside `/bite/seed` (the seed) and `/bite/time_scale`. `master`: the ROS master
        across a lossy link from some robots (bite.sim.master): they start late, and so
        does each behaviour they start; none (the default): no master in the way."""
        self.plan = plan
        self._policy = policy
        self._handlers = {Send: self._send, ToEngine: self._to_engine, Inform: self._inform,
                          Deliver: self._deliver, StartEntry: self._start_action,
                          StopEntry: self._stop, CallAllocate: self._call_method,
                          CallVote: self._call_method, EngineEvent: self._event,
                          Halt: self._halt}
        self.rng = random.Random(seed)
        self.net = net
        self.time_scale = time_scale
        self.behavior_classes: Mapping[str, type] = (
            behaviors if behaviors is not None else sample_behaviors())
        self.params: Dict[str, object] = {"/bite/seed": seed, "/bite/time_scale": time_scale,
                                          **(params or {})}
        self.spawn_delay = spawn_delay
        self.master = master
        self._late: set = set()      # robots whose main node has not started yet
        self.method_delay = method_delay
        # allocation and vote methods by name, as plan.xml names them; by default the
        # standard ones of Allocate.py and Vote.py
        self.methods: Dict[str, Callable[..., object]] = dict(
            methods if methods is not None else
            {**protocols.ALLOCATE_METHODS, **protocols.VOTE_METHODS})
        self.now = 0.0
        self.trace: List[TraceLine] = []
        self.messages = 0
        self.refused = 0          # messages the team channel's filter would have refused
        self._queue: List[Tuple[float, int, Callable[[], None]]] = []
        self._seq = itertools.count()
        self._ticks: Dict[str, float] = {}
        self.links = Links(net, self.rng)      # the network between the robots
        self._restarts_until = 0.0   # a robot is due to start again until then
        self._pauses: List[Tuple[str, float, float]] = []
        team = tuple(sorted(robots))
        self.robots: Dict[str, SimRobot] = {
            name: SimRobot(name, Engine(name, plan, team, engine_config, policy()),
                           KnowledgeBase(name, plan, team, policy(), KbConfig()))
            for name in team}

    # ------------------------------------------------------------ running
    def at(self, delay: float, action: Callable[[], None]) -> None:
        heapq.heappush(self._queue, (self.now + max(0.0, delay), next(self._seq), action))

    def write(self, name: str, facts: Sequence[Tuple[str, str]]) -> None:
        """Robot `name`'s knowledge base takes these updates now, as from a behaviour
        (before `run`: knowledge the robot has as the mission starts)."""
        for key, value in facts:
            self._write(self.robots[name], key, value)

    def kill(self, name: str, at: float) -> None:
        """Robot `name` stops dead at virtual time `at` (no goodbye message)."""
        def die() -> None:
            robot = self.robots[name]
            if name in self._late:          # killed before it started: it never will
                self._late.discard(name)
                self.trace.append(TraceLine(self.now, name, "KILLED"))
            elif robot.alive and robot.halted is None:
                robot.alive = False
                self._end_behaviors(robot)
                self.trace.append(TraceLine(self.now, name, "KILLED"))
        heapq.heappush(self._queue, (at, next(self._seq), die))

    def restart(self, name: str, down: float, up: float) -> None:
        """Robot `name`'s main node dies at `down` (its behaviours are ended, no goodbye)
        and is started again at `up` with a new incarnation, as roslaunch's respawn
        does; its knowledge base lives on. It rejoins the team where the team is."""
        self.kill(name, down)
        self._restarts_until = max(self._restarts_until, up)   # the run is not over

        def start_again() -> None:
            robot = self.robots[name]
            if robot.alive or robot.halted is not None:
                return
            old = robot.engine
            robot.engine = Engine(name, self.plan, old.team, old.config, self._policy(),
                                  incarnation=old.incarnation + 1)
            robot.feed, robot.stacks = KnowledgeFeed(name), StackFeed()   # a new process
            robot.alive = True
            self.trace.append(TraceLine(self.now, name, "RESTARTED"))
            self._apply(robot, robot.start(self.now, rejoin=True))
            self._schedule_tick(robot)
        heapq.heappush(self._queue, (up, next(self._seq), start_again))

    def restart_kb(self, name: str, at: float) -> None:
        """Robot `name`'s knowledge base dies at `at` and is started again at once, as
        roslaunch's respawn does: it forgets every fact and numbers its messages anew
        (a larger incarnation: the ROS node takes a millisecond clock, here virtual
        milliseconds); its main node and behaviours live on."""
        def again() -> None:
            robot = self.robots[name]
            if not robot.alive or robot.halted is not None:
                return
            old = robot.kb
            robot.kb = KnowledgeBase(name, self.plan, old.team, self._policy(), old.config,
                                     incarnation=max(old.incarnation + 1,
                                                     int(self.now * 1000)))
            self.trace.append(TraceLine(self.now, name, "KB_RESTARTED"))
            robot.stacks = StackFeed()    # (on ROS: the latched knowledge/stack)
            self._apply(robot, [])
            self._schedule_tick(robot)
        heapq.heappush(self._queue, (at, next(self._seq), again))

    def _end_behaviors(self, robot: SimRobot) -> None:
        for process in robot.behaviors.values():
            process.end()
        robot.behaviors.clear()

    def cut(self, sender: str, receiver: str, start: float, end: float) -> None:
        self.links.cut(sender, receiver, start, end)

    def lossy(self, sender: str, receiver: str, loss: float, start: float,
              end: float) -> None:
        self.links.lossy(sender, receiver, loss, start, end)

    def dropping(self, sender: str, receiver: str, loss: float, start: float,
                 end: float) -> None:
        self.links.dropping(sender, receiver, loss, start, end)

    def stall(self, sender: str, receiver: str, start: float, end: float) -> None:
        self.links.stall(sender, receiver, start, end)

    def pause(self, name: str, start: float, end: float) -> None:
        """Robot `name` is frozen between virtual times `start` and `end` (SIGSTOP, an
        overloaded machine): it does nothing, and what is sent to it waits, as in its
        socket buffers, until it runs on."""
        self._pauses.append((name, start, end))

    def _paused_until(self, name: str) -> Optional[float]:
        ends = [end for n, start, end in self._pauses if n == name and start <= self.now < end]
        return max(ends) if ends else None

    def _when_running(self, robot: SimRobot, action: Callable[[], None]
                      ) -> Callable[[], None]:
        """`action`, put off while `robot` is frozen."""
        def run() -> None:
            end = self._paused_until(robot.name)
            if end is not None:
                heapq.heappush(self._queue, (end, next(self._seq), run))
                return
            action()
        return run

    def run(self, until: float = 3600.0, max_events: int = 5_000_000) -> bool:
        """Run until every live robot halted (True) or `until` virtual seconds pass."""
        lates = self.master.start_delays(self.robots, self.rng) if self.master else {}
        for robot in self.robots.values():
            if (late := lates.get(robot.name, 0.0)):   # still registering with the master
                robot.alive = False
                self._late.add(robot.name)
                self._restarts_until = max(self._restarts_until, self.now + late)
                heapq.heappush(self._queue, (self.now + late, next(self._seq),
                                             functools.partial(self._start_late, robot)))
                continue
            self._apply(robot, robot.start(self.now))
            self._schedule_tick(robot)
        events = 0
        while self._queue and events < max_events:
            if self.now >= self._restarts_until and \
                    all(r.halted is not None or not r.alive for r in self.robots.values()):
                return True
            when, _n, action = heapq.heappop(self._queue)
            if when > until:
                break
            self.now = when
            action()
            events += 1
        return all(r.halted is not None or not r.alive for r in self.robots.values())

    def _start_late(self, robot: SimRobot) -> None:
        if robot.name in self._late:     # (not killed while it was registering)
            self._late.discard(robot.name)
            robot.alive = True
            self._apply(robot, robot.start(self.now))
            self._schedule_tick(robot)

    def _lingers(self, robot: SimRobot) -> bool:
        """A halted robot goes on a while, as BITE.py does (LINGER): heartbeats that say
        it halted, COMMITs for teammates' late READYs, until its teammates are done."""
        return robot.halted is not None and not robot.engine.peers_done() and \
            self.now - robot.halted_at < LINGER

    def _schedule_tick(self, robot: SimRobot) -> None:
        if not robot.alive or (robot.halted is not None and not self._lingers(robot)):
            return
        when = max(min(robot.engine.next_deadline(), robot.kb.next_deadline()),
                   self.now + 1e-4)
        if self._ticks.get(robot.name) == when:
            return
        self._ticks[robot.name] = when

        def tick() -> None:
            if self._ticks.get(robot.name) != when or not robot.alive or \
                    (robot.halted is not None and not self._lingers(robot)):
                return
            self._apply(robot, robot.engine.on_tick(self.now))
            self._apply(robot, robot.kb.on_tick(self.now))
            self._schedule_tick(robot)
        heapq.heappush(self._queue, (when, next(self._seq), self._when_running(robot, tick)))

    # ------------------------------------------------------------ network
    def _broadcast(self, sender: str, msg: TeamMsg) -> None:
        self.messages += 1
        for name, robot in self.robots.items():
            if name == sender:
                continue
            for delay in self.links.delays(sender, name, self.now):
                self.at(delay, self._when_running(
                    robot, lambda r=robot, m=msg: self._receive(r, m)))

    def _receive(self, robot: SimRobot, msg: TeamMsg) -> None:
        if not robot.alive:
            return
        if refusal(msg, self.robots) is not None:
            # what the ROS channel would not take in (bite.team.validate), the robot never sees
            self.refused += 1
            return
        if robot.feed.wants(msg, self.now):
            self._apply(robot, robot.kb.on_message(msg, self.now))
        self._apply(robot, robot.engine.on_message(msg, self.now))
        self._schedule_tick(robot)

    # ------------------------------------------------------------ actions
    def _apply(self, robot: SimRobot, actions: List[object]) -> None:
        if not robot.alive:
            return
        carry_out(self._handlers, actions, "bite.sim", robot)
        news = robot.stacks.news(status_view(robot.engine))
        if news is not None:
            self._apply(robot, robot.kb.on_local_stack(news.items, self.now, news.failed))
        self._schedule_tick(robot)

    def _send(self, robot: SimRobot, action: Send) -> None:
        self._broadcast(robot.name, action.msg)

    def _to_engine(self, robot: SimRobot, action: ToEngine) -> None:
        self._apply(robot, robot.engine.on_fact(action.fact, self.now))

    def _inform(self, robot: SimRobot, action: Inform) -> None:
        self._apply(robot, robot.kb.on_inform(action.facts, self.now))

    def _deliver(self, robot: SimRobot, action: Deliver) -> None:
        for ident in action.entries:
            process = robot.behaviors.get(ident)
            if process is not None:
                process.deliver(action.fact)

    def _start_action(self, robot: SimRobot, action: StartEntry) -> None:
        self._start(robot, action.entry, action.behavior)

    def _stop(self, robot: SimRobot, action: StopEntry) -> None:
        process = robot.behaviors.pop(action.entry.ident, None)
        if process is not None:
            process.stop()

    def _event(self, robot: SimRobot, action: EngineEvent) -> None:
        self.trace.append(TraceLine(self.now, robot.name, action.kind, action.node,
                                    action.team, action.params, action.detail,
                                    action.cause, action.barrier, action.peer))

    def _halt(self, robot: SimRobot, action: Halt) -> None:
        robot.halted = action
        robot.halted_at = self.now

    def _start(self, robot: SimRobot, entry: Entry, behavior: str) -> None:
        """A behaviour process for `entry`, up after the spawn delay (as ROSLaunch's)."""
        process = SimProcess(
            robot.name, entry.ident, entry.team, entry.node, behavior, entry.params,
            self.behavior_classes.get(behavior, BehaviorBase), self.params,
            read=lambda k, r=robot: r.kb.value(k),   # (a restarted kb too)
            write=lambda k, v, to, r=robot: self._write(r, k, v, to),
            at=lambda d, a, r=robot: self.at(d, self._when_running(r, a)),
            exited=lambda code, r=robot, e=entry: self._exited(r, e, code))
        old = robot.behaviors.get(entry.ident)
        if old is not None:
            old.end()
        robot.behaviors[entry.ident] = process

        def spawned() -> None:
            if robot.alive and robot.behaviors.get(entry.ident) is process:
                process.spawn(robot.kb.attach(entry.ident))
        delay = self.rng.uniform(*self.spawn_delay)
        if self.master is not None:
            delay += self.master.spawn_delay(robot.name, self.rng)
        self.at(delay, self._when_running(robot, spawned))

    def _exited(self, robot: SimRobot, entry: Entry, code: int) -> None:
        """A behaviour crashed: the engine hears its exit code, as from the spawner."""
        def told() -> None:
            if robot.alive and robot.behaviors.get(entry.ident) is not None and \
                    robot.behaviors[entry.ident].ended:
                note = robot.behaviors.pop(entry.ident).crash
                self._apply(robot, robot.engine.on_behavior_exit(entry.ident, code,
                                                                 self.now, note))
        self.at(0.0, self._when_running(robot, told))

    def _write(self, robot: SimRobot, key: str, value: str, to: Sequence[str] = ()) -> None:
        if robot.alive and robot.halted is None:
            self._apply(robot, robot.kb.local_update(key, value, self.now, to))

    def _call_method(self, robot: SimRobot, call: object) -> None:
        def answer() -> None:
            if not robot.alive:
                return
            engine = robot.engine
            try:
                assert isinstance(call, (CallAllocate, CallVote))
                got = self.methods[call.method](call.nodes, call.team, robot.name)
                if isinstance(call, CallAllocate):
                    actions = engine.on_allocate_answer(call.request, got.node, got.team,
                                                        got.params, self.now)
                else:
                    actions = engine.on_vote_answer(call.request, got.node, got.params,
                                                    self.now)
            except (KeyError, protocols.ProtocolError) as error:
                actions = engine.on_method_error(call.request, str(error), self.now)
            self._apply(robot, actions)
        self.at(self.method_delay, self._when_running(robot, answer))

    # ------------------------------------------------------------ results
    def lines(self, robot: Optional[str] = None, kind: Optional[str] = None
              ) -> List[TraceLine]:
        return [t for t in self.trace if (robot is None or t.robot == robot) and
                (kind is None or t.kind == kind)]

    def halted_ok(self) -> bool:
        return all((r.halted is not None and r.halted.ok) or not r.alive
                   for r in self.robots.values())

    def survivors(self) -> List[str]:
        return [n for n, r in self.robots.items() if r.alive]
