"""Faults a team must heal from, drawn from a seed, and what "healed" means.

A partition cuts the links between one part of the team and the rest, both ways or one
way only (a robot that still hears the others but is not heard: a flaky radio, an
overloaded machine); a lossy link loses packets between one part and the rest, each
connection a TCP one that stalls and delivers late, in order, as between two hosts on a bad network (never drawn: the
tests that want it name it); a pause freezes one robot (SIGSTOP, a swapped-out machine); a
restart kills one robot's main node and starts it again (roslaunch's respawn). Every
fault ends, and once the last one has, the team must finish the plan as one team. The
simulation tests and `bite_sim --faults-seed` draw them here, so a failing seed can be
replayed and watched.
"""
from __future__ import annotations

import random
from dataclasses import dataclass
from typing import List, Sequence, Tuple

from bite.sim.simulation import Simulation
from bite.runs.story import check_agreement
from bite.team.eventkinds import DECISION, MERGE

KINDS = ("two-way", "one-way", "pause", "restart")
SETTLE = 5.0   # seconds after the last fault ends from which decisions must agree


@dataclass(frozen=True)
class Fault:
    """One fault between virtual times `start` and `end`: `robots` are the part cut
    off (partitions) or behind a lossy link (losing `loss` of its packets: under TCP,
    `lossy`, late and in order; datagrams, `dropping`, each lost or not), the robot
    frozen (pause), or the robot whose main node dies at `start` and is started again
    at `end` (restart)."""

    kind: str
    robots: Tuple[str, ...]
    start: float
    end: float
    loss: float = 0.2     # a lossy link's packet loss

    def apply(self, sim: Simulation) -> None:
        if self.kind == "pause":
            sim.pause(self.robots[0], self.start, self.end)
            return
        if self.kind == "restart":
            sim.restart(self.robots[0], self.start, self.end)
            return
        rest = [r for r in sim.robots if r not in self.robots]
        for inside in self.robots:
            for outside in rest:
                if self.kind in ("lossy", "dropping"):
                    lose = sim.lossy if self.kind == "lossy" else sim.dropping
                    lose(inside, outside, self.loss, self.start, self.end)
                    lose(outside, inside, self.loss, self.start, self.end)
                    continue
                sim.cut(inside, outside, self.start, self.end)
                if self.kind == "two-way":
                    sim.cut(outside, inside, self.start, self.end)

    def __str__(self) -> str:
        if self.kind in ("lossy", "dropping"):
            return (f"{self.kind} ({self.loss:.0%}) between {'+'.join(self.robots)} and the rest "
                    f"from {self.start:.1f} s to {self.end:.1f} s")
        return (f"{self.kind} {'+'.join(self.robots)} from {self.start:.1f} s "
                f"to {self.end:.1f} s")


def draw(seed: int, robots: Sequence[str], earliest: float = 2.0, latest: float = 50.0,
         shortest: float = 1.0, longest: float = 10.0) -> List[Fault]:
    """One or two faults at random moments of the mission's first half, each lasting
    `shortest` to `longest` seconds; the same seed gives the same faults."""
    rng = random.Random(seed)
    faults = []
    for _ in range(rng.randint(1, 2)):
        kind = rng.choice(KINDS)
        start = rng.uniform(earliest, latest)
        end = start + rng.uniform(shortest, longest)
        if kind in ("pause", "restart"):
            part: Tuple[str, ...] = (rng.choice(list(robots)),)
        else:
            part = tuple(sorted(rng.sample(list(robots), rng.randint(1, len(robots) - 1))))
        faults.append(Fault(kind, part, start, end))
    return faults


def healed_problems(sim: Simulation, faults: Sequence[Fault],
                    timeout: float = 2.0) -> List[str]:
    """What is wrong with a finished run after `faults` (empty when the team healed):
    every robot halted ok; the robots that finished after the last fault (plus a failure
    timeout: a part may end the plan alone before it hears the rest again), except those
    that finished because half the team or more had, took their last decision together, as
    one team holding all of them; and after the last fault (plus
    SETTLE) every barrier agrees."""
    problems = []
    for name, robot in sim.robots.items():
        if robot.halted is None:
            problems.append(f"{name} did not halt (phase {robot.engine.phase})")
        elif not robot.halted.ok:
            problems.append(f"{name} halted not ok: {robot.halted.reason}")
    ended = max(f.end for f in faults)
    # a robot that finished because half the team or more had while it was apart (a MERGE
    # event without a node) ends with them, not with a decision of its own
    joined = {t.robot for t in sim.trace if t.kind == MERGE and not t.node}
    late = tuple(sorted(name for name, robot in sim.robots.items()
                        if robot.halted is not None and robot.halted_at > ended + timeout
                        and name not in joined))
    last = {}
    for line in sim.trace:
        if line.kind == DECISION and line.robot in late:
            last[line.robot] = (line.barrier, line.team)
    if late and (len(set(last.values())) != 1 or
                 not set(late) <= set(next(iter(last.values()))[1])):
        problems.append(f"the last decisions are not one team's: {last}")
    problems += check_agreement([t for t in sim.trace if t.time > ended + SETTLE])
    return problems
