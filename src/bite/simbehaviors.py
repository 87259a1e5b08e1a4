"""The sample mission's behaviours (docs/algorithm.md §4) as scripts on the simulation's clock.

They tell the same story as `src/sample/*.py` on ROS, with the same random timings (in
plan seconds, divided by the time scale), so the engine meets the same schedules in a unit
test as in a real run. Each resets what a later condition test depends on *before* the
update that leads to that test, which keeps the story race-free at any time scale:
MoveToDestination clears EnemyDestroyed before reporting; the AttackFromSide that destroys
the enemy clears Attack and the destination facts before EnemyDestroyed; it toggles
OddNumberOfEnemiesDestroyed only if nobody has toggled it yet this round.
"""
from __future__ import annotations

import random
from typing import Callable, Dict, Optional, Set, Tuple, Type

from bite.knowledge import FALSE, TRUE, Fact


class SimContext:
    """What a scripted behaviour may do: read, write, and schedule on the virtual clock."""

    def __init__(self, robot: str, team: Tuple[str, ...], params: Tuple[str, ...],
                 read: Callable[[str], str], write: Callable[[str, str], None],
                 schedule: Callable[[float, Callable[[], None]], None],
                 rng: random.Random, time_scale: float,
                 failed: Callable[[], Set[str]] = set) -> None:
        self.robot = robot
        self.failed = failed
        self.team = team
        self.params = params
        self.read = read
        self.write = write
        self._schedule = schedule
        self.rng = rng
        self.time_scale = time_scale
        self.stopped = False
        self._seen: Set[Tuple[str, int]] = set()

    def first_time(self, fact: Fact) -> bool:
        """Whether this version is new to the behaviour: as the ROS behaviour process
        does (bite.behavior), a version handed twice (a restarted knowledge base hands
        again what it is sent again) reaches on_receive once."""
        if fact.ident in self._seen:
            return False
        self._seen.add(fact.ident)
        return True

    def after(self, plan_seconds: float, action: Callable[[], None]) -> None:
        """Run `action` after `plan_seconds` (scaled), unless the behaviour stopped."""
        def guarded() -> None:
            if not self.stopped:
                action()
        self._schedule(plan_seconds / self.time_scale, guarded)


class SimBehavior:
    """Base: `run` when the process is up, `on_receive` per delivered version."""

    def __init__(self, ctx: SimContext) -> None:
        self.ctx = ctx

    def run(self) -> None:
        pass

    def on_receive(self, key: str, value: str) -> None:
        pass

    def on_teammate_failed(self, robot: str) -> None:
        pass


class Initialize(SimBehavior):
    """Counts the robots that reached the destination; sets AllRobotsReachedDestination."""

    def __init__(self, ctx: SimContext) -> None:
        super().__init__(ctx)
        self.reached: Set[str] = set()

    def on_receive(self, key: str, value: str) -> None:
        if key == "ReachedDestination" and not self.ctx.stopped:
            self.reached.add(value)
            self._check()

    def on_teammate_failed(self, robot: str) -> None:
        self._check()

    def _check(self) -> None:
        if self.reached and set(self.ctx.team) - self.ctx.failed() <= self.reached:
            self.ctx.write("AllRobotsReachedDestination", TRUE)


class MoveToDestination(SimBehavior):
    def run(self) -> None:
        def arrive() -> None:
            self.ctx.write("EnemyDestroyed", FALSE)
            self.ctx.write("ReachedDestination", self.ctx.robot)
        self.ctx.after(self.ctx.rng.uniform(3, 13), arrive)


class Patrol(SimBehavior):
    pass


class SearchEnemy(SimBehavior):
    def run(self) -> None:
        def look() -> None:
            if self.ctx.read("Attack") != TRUE:
                self.ctx.write("EnemyFound", self.ctx.robot)
                self.ctx.after(self.ctx.rng.uniform(3, 13), look)
        self.ctx.after(self.ctx.rng.uniform(3, 13), look)


class WaitForInformation(SimBehavior):
    """Counts EnemyFound reports; at 5 it sets Attack."""

    def __init__(self, ctx: SimContext) -> None:
        super().__init__(ctx)
        self.reports = 0

    def on_receive(self, key: str, value: str) -> None:
        if key == "EnemyFound" and not self.ctx.stopped:
            self.reports += 1
            if self.reports == 5:
                self.ctx.write("Attack", TRUE)


class Attack(SimBehavior):
    pass


class AttackFromSide(SimBehavior):
    def __init__(self, ctx: SimContext) -> None:
        super().__init__(ctx)
        self.odd_at_start: Optional[str] = None

    def run(self) -> None:
        self.odd_at_start = self.ctx.read("OddNumberOfEnemiesDestroyed")

        def strike() -> None:
            if self.ctx.read("EnemyDestroyed") == TRUE:
                return
            for key in ("Attack", "AllRobotsReachedDestination"):
                self.ctx.write(key, FALSE)
            odd = self.ctx.read("OddNumberOfEnemiesDestroyed")
            if odd == self.odd_at_start:
                self.ctx.write("OddNumberOfEnemiesDestroyed", FALSE if odd == TRUE else TRUE)
            self.ctx.write("EnemyDestroyed", TRUE)
        self.ctx.after(self.ctx.rng.uniform(3, 23), strike)


SAMPLE: Dict[str, Type[SimBehavior]] = {
    cls.__name__: cls for cls in (Initialize, MoveToDestination, Patrol, SearchEnemy,
                                  WaitForInformation, Attack, AttackFromSide)}
