"""The engine's own CPU per decision: one robot's recorded inputs fed to a fresh engine.

A simulated sample mission (8 robots, seed 1, no ROS) is run once with every input of
one robot's engine recorded (team messages, condition facts, method answers, behaviour
exits, ticks, in order, with their times). The recording is then fed to a new engine of
that robot, again and again, and the CPU time of the feeding (time.process_time) is
divided by the decisions the engine took. The engine is pure, so every replay is the
same run; what is measured is the engine alone, without the simulation, ROS or a
knowledge base.

    python3 bench/engine_cpu.py [--repeat 30] [--src DIR]

`--src` takes another checkout's src/ (the engine before a change), so both can be
measured on the same machine minutes apart.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from typing import List, Tuple

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), ".."))
INPUTS = ("start", "on_message", "on_fact", "on_allocate_answer", "on_vote_answer",
          "on_method_error", "on_behavior_exit", "on_tick", "on_abandon")


def record(robot: str, robots: int, seed: int) -> Tuple[tuple, list]:
    """The engine's construction arguments and every input it took, in order."""
    from bite.engine import Engine
    from bite.plan.model import load_plan, package_plan_paths
    from bite.sim.simulation import Simulation
    calls: List[Tuple[str, tuple, dict]] = []
    made: List[tuple] = []
    originals = {name: getattr(Engine, name) for name in INPUTS}
    original_init = Engine.__init__

    def init(self, *args, **kwargs):
        if args[0] == robot:
            made.append((args, kwargs))
        original_init(self, *args, **kwargs)

    def wrap(name):
        def recorded(self, *args, **kwargs):
            if self.robot == robot:
                calls.append((name, args, kwargs))
            return originals[name](self, *args, **kwargs)
        return recorded
    Engine.__init__ = init
    for name in INPUTS:
        setattr(Engine, name, wrap(name))
    try:
        plan = load_plan(*package_plan_paths(ROOT))
        sim = Simulation(plan, [f"robot{i}" for i in range(1, robots + 1)], seed=seed)
        assert sim.run(), "the recorded mission finishes"
    finally:
        Engine.__init__ = original_init
        for name, method in originals.items():
            setattr(Engine, name, method)
    return made[0], calls


def replay(made: tuple, calls: list) -> Tuple[float, int]:
    """CPU seconds of feeding `calls` to a new engine, and the decisions it took."""
    from bite.engine import Engine
    from bite.team.messages import EngineEvent
    args, kwargs = made
    engine = Engine(*args, **kwargs)
    decisions = 0
    began = time.process_time()
    for name, call_args, call_kwargs in calls:
        for action in getattr(engine, name)(*call_args, **call_kwargs):
            if isinstance(action, EngineEvent) and action.kind == "DECISION":
                decisions += 1
    return time.process_time() - began, decisions


def main() -> int:
    parser = argparse.ArgumentParser(prog="engine_cpu", description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=30)
    parser.add_argument("--robots", type=int, default=8)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--robot", default="robot4")
    parser.add_argument("--src", default=os.path.join(ROOT, "src"))
    args = parser.parse_args()
    sys.path.insert(0, os.path.realpath(args.src))
    made, calls = record(args.robot, args.robots, args.seed)
    replay(made, calls)                       # warm-up
    runs = [replay(made, calls) for _ in range(args.repeat)]
    decisions = runs[0][1]
    per = sorted(cpu / decisions * 1e3 for cpu, _d in runs)
    print(f"{args.src}: {len(calls)} inputs, {decisions} decisions of {args.robot} "
          f"({args.robots} robots, seed {args.seed}); engine CPU per decision: median "
          f"{statistics.median(per):.3f} ms, best {per[0]:.3f} ms, over {args.repeat} "
          "replays")
    return 0


if __name__ == "__main__":
    sys.exit(main())
