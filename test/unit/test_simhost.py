"""The simulation's behaviour processes (bite.sim.host): BehaviorBase classes written for
ROS, run on a virtual clock with what the ROS process promises them; first one process
alone on a hand-driven clock, then crashing behaviours in a whole simulation."""
import heapq
import itertools
import os

import pytest

from bite.team import causes
from bite.behaviorbase import BehaviorBase
from bite.engine import EngineConfig
from bite.knowledge.facts import TEAM_KEY, TEAM_ORIGIN, Fact
from bite.plan.model import load_plan
from bite.sim.simulation import Simulation
from bite.sim.host import BehaviorClasses, SimProcess, registry_of, sample_behaviors

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))


class Clock:
    """A virtual clock driven by the test, and a knowledge base that is a dict; with
    `echo`, each write comes back at once to the process that made it, as the
    simulation's knowledge base hands a robot's own versions to its entries."""

    def __init__(self, echo=False):
        self.now = 0.0
        self.queue = []
        self.seq = itertools.count()
        self.kb = {}
        self.writes = []
        self.exits = []
        self.echo = echo

    def at(self, delay, action):
        heapq.heappush(self.queue, (self.now + delay, next(self.seq), action))

    def advance(self, until):
        while self.queue and self.queue[0][0] <= until:
            self.now, _, action = heapq.heappop(self.queue)
            action()
        self.now = until

    def process(self, cls, team=("r1", "r2"), time_scale=1.0):
        def write(key, value, to):
            self.kb[key] = value
            self.writes.append((self.now, key, value, tuple(to)))
            if self.echo:
                process.deliver(fact(100 + len(self.writes), key, value, origin="r1"))
        process = SimProcess("r1", "e1", team, "node", cls.__name__, "left,up", cls,
                             {"/bite/seed": 7, "/bite/time_scale": time_scale},
                             read=lambda k: self.kb.get(k, "False"), write=write,
                             at=self.at, exited=self.exits.append)
        return process


def fact(clock, key, value, origin="r2"):
    return Fact(clock=clock, origin=origin, key=key, value=value)


class Reporter(BehaviorBase):
    """Reports every 5 plan seconds until stopped, then says it ended."""

    def __init__(self, robotName, behaviorName, params=()):
        super().__init__(robotName, behaviorName, params)
        self.at_start = self.getKnowledge("Start")      # usable in __init__
        self.terminated = False

    def run(self):
        count = 0
        while self.sleep(5):
            count += 1
            self.update("Report", count)
        self.update("Ended", self.params[0])

    def onTerminate(self):
        self.terminated = True


def test_run_sleeps_on_the_virtual_clock_and_a_stop_ends_its_sleep():
    clock = Clock()
    clock.kb["Start"] = "yes"
    process = clock.process(Reporter, time_scale=2.0)
    process.spawn([])
    behavior = process.behavior
    assert behavior.at_start == "yes" and behavior.params == ["left", "up"]
    assert (behavior.entry, behavior.node, behavior.team) == ("e1", "node", ["r1", "r2"])
    assert clock.writes == [], "nothing before the first sleep ends"
    clock.advance(7.6)             # 5 plan seconds at time scale 2: 2.5, 5.0, 7.5
    assert [(t, k, v) for t, k, v, _ in clock.writes] == [
        (2.5, "Report", "1"), (5.0, "Report", "2"), (7.5, "Report", "3")]
    process.stop()
    assert behavior.terminated and behavior.isStopped()
    assert clock.writes[-1][1:3] == ("Ended", "left"), "sleep returned False, run() ended"
    clock.advance(100.0)
    assert len(clock.writes) == 4, "nothing after the stop"


class Counter(BehaviorBase):
    """Writes in onReceive; its own write comes back to it at once (Clock(echo=True))."""

    def __init__(self, robotName, behaviorName, params=()):
        super().__init__(robotName, behaviorName, params)
        self.got = []
        self.depth = 0
        self.deepest = 0

    def onReceive(self, key, value):
        self.depth += 1
        self.deepest = max(self.deepest, self.depth)
        self.got.append((key, value, list(self.team)))
        if key == "Ping":
            self.update("Pong", value)
        self.depth -= 1


def test_each_version_once_never_two_at_a_time_and_the_team_before_its_news():
    clock = Clock(echo=True)
    process = clock.process(Counter)
    process.deliver(fact(1, "Early", "x"))      # before the process is up: not its own
    process.spawn([fact(2, "Ping", "1")])        # the backlog, before run()
    behavior = process.behavior
    process.deliver(fact(2, "Ping", "1"))        # the same version again
    process.deliver(fact(3, TEAM_KEY, "r1,r2", origin=TEAM_ORIGIN))   # unchanged: no call
    process.deliver(fact(4, TEAM_KEY, "r1", origin=TEAM_ORIGIN))
    assert behavior.got == [("Ping", "1", ["r1", "r2"]), ("Pong", "1", ["r1", "r2"]),
                            (TEAM_KEY, "r1", ["r1"])]
    assert behavior.deepest == 1, "the Pong waited for the Ping's onReceive to return"


class Crasher(BehaviorBase):
    def run(self):
        self.sleep(1)
        raise RuntimeError("on purpose")


class CrashOnNews(BehaviorBase):
    def onReceive(self, key, value):
        raise ValueError(key)


def test_an_exception_is_a_crash_unless_the_entry_was_stopped():
    clock = Clock()
    process = clock.process(Crasher)
    process.spawn([])
    clock.advance(2.0)
    assert clock.exits == [1] and process.ended
    clock = Clock()
    process = clock.process(Crasher)
    process.spawn([])
    process.stop()                  # run() raises after its sleep returned False
    clock.advance(2.0)
    assert clock.exits == []
    clock = Clock()
    process = clock.process(CrashOnNews)
    process.spawn([])
    process.deliver(fact(1, "News", "x"))
    assert clock.exits == [1]
    process.deliver(fact(2, "News", "y"))
    assert clock.exits == [1], "nothing reaches a crashed process"


class Stubborn(BehaviorBase):
    def run(self):
        while True:
            self.sleep(1)           # ignores that sleep says it was stopped


def test_a_run_that_ignores_the_stop_is_given_up_and_the_simulation_goes_on():
    clock = Clock()
    process = clock.process(Stubborn)
    process.spawn([])
    clock.advance(3.0)
    process.stop()
    assert process.ended and process._glet.dead
    clock.advance(10.0)


def test_a_launchers_table_is_read_without_running_it(tmp_path):
    table = registry_of(os.path.join(ROOT, "src", "BehaviorLauncher.py"))
    assert table["SearchEnemy"] == "sample.search_enemy:SearchEnemy"
    assert issubclass(sample_behaviors()["SearchEnemy"], BehaviorBase)
    bad = tmp_path / "BehaviorLauncher.py"
    bad.write_text("import rospy\nTABLE = {}\n")
    with pytest.raises(ValueError, match="BEHAVIORS"):
        registry_of(str(bad))
    (tmp_path / "mine.py").write_text("class NotABehaviour:\n    pass\n")
    bad.write_text("BEHAVIORS = {'Mine': 'mine:NotABehaviour'}\n")
    with pytest.raises(TypeError, match="not a BehaviorBase subclass"):
        BehaviorClasses(str(bad))["Mine"]


def test_the_crash_plan_restarts_the_crashing_behaviour_then_gives_up_as_on_ros():
    """test/rostest/crash.test's plan, in the simulation with the same behaviours."""
    plan = load_plan(os.path.join(ROOT, "test", "plans", "crash.xml"),
                     os.path.join(ROOT, "dependencies.xml"))
    fixtures = BehaviorClasses(os.path.join(ROOT, "test", "packages", "bite_fixtures", "src",
                                            "BehaviorLauncher.py"))
    sim = Simulation(plan, ["robot1", "robot2"], seed=1, params={"/bite/finish_after": 15},
                     engine_config=EngineConfig(on_gave_up="wait"),   # as crash.test
                     behaviors=fixtures)
    assert sim.run(until=200) and sim.halted_ok()
    for robot in ("robot1", "robot2"):
        crashes = [(t.node, t.cause) for t in sim.lines(robot, "FAILURE")]
        assert crashes == [("crasher", causes.BEHAVIOUR_CRASHED)] * 2 + [
            ("crasher", causes.BEHAVIOUR_GAVE_UP)]
        assert [t.cause for t in sim.lines(robot, "HALT")] == [causes.PLAN_FINISHED]
