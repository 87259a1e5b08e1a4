"""What one-way link cuts do to the sample mission, in the simulation (no ROS).

Each run cuts one direction of one link (robot a stops hearing robot b, everything else
intact) for three failure timeouts at a random moment of the 3-robot sample mission, and
sorts the outcome by how many robots finished the plan, how many halted because the team
declared them failed, and whether any robot was left waiting at a barrier (the hang this
must never show). Seeded: the same count always gives the same table.

    python3 bench/cuts.py 150
"""
from __future__ import annotations

import collections
import os
import random
import sys
from typing import Counter, Tuple

from bite.engine import EngineConfig
from bite.plan.model import Plan, load_plan
from bite.sim.simulation import Simulation

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), ".."))
ROBOTS = ["robot1", "robot2", "robot3"]


def outcome(plan: Plan, seed: int, pick: random.Random) -> Tuple[int, int, bool]:
    """(robots that finished, robots halted as failed, some robot waits at a barrier)."""
    sender, receiver = pick.sample(ROBOTS, 2)
    start = pick.uniform(0.0, 90.0)
    sim = Simulation(plan, ROBOTS, seed=seed)
    sim.cut(sender, receiver, start, start + 3 * EngineConfig().failure_timeout)
    sim.run(until=3000)
    robots = sim.robots.values()
    finished = sum(1 for r in robots if r.halted is not None and r.halted.ok)
    halted = sum(1 for r in robots if r.halted is not None and not r.halted.ok)
    waiting = any(r.halted is None and r.engine.barrier is not None for r in robots)
    return finished, halted, waiting


def main() -> int:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 150
    pick = random.Random(7)
    plan = load_plan(os.path.join(ROOT, "plan.xml"), os.path.join(ROOT, "dependencies.xml"))
    table: Counter[Tuple[int, int, bool]] = collections.Counter(
        outcome(plan, seed, pick) for seed in range(runs))
    print("| finished the plan | halted as failed | waiting at a barrier | runs |")
    print("|---|---|---|---|")
    for (finished, halted, waiting), count in sorted(table.items(), reverse=True):
        print(f"| {finished} | {halted} | {'yes' if waiting else 'no'} | {count} |")
    return 1 if any(waiting for _f, _h, waiting in table) else 0


if __name__ == "__main__":
    sys.exit(main())
