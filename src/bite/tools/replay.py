"""`bite_sim --replay TRACE`: a counterexample of bite_explore (bite.explore.trace) run
again on the real engines, printed as bite_sim prints a run: each step the trace takes,
then what each robot published because of it, in the story's lines. After the last step
the fault-free fair continuation runs on (bite.explore.fair), printed alike, until every
live robot has halted or the horizon; then the property is checked again.

Exits 1 when the trace still breaks its property (FAILED, as bite_sim says of a run that
went wrong), 0 when it no longer does (the engine was mended), 2 for a trace that cannot
be read or does not fit the plan and engine.
"""
from __future__ import annotations

import os
from typing import List

from bite.explore.properties import liveness
from bite.explore.trace import TraceError, parse, replay
from bite.explore.world import Happened, World
from bite.plan.model import PlanError, load_plan
from bite.sim.simulation import TraceLine

HORIZON = 120.0     # virtual seconds of the continuation, as bite_explore's default


def story_line(happened: Happened) -> str:
    event = happened.event
    return str(TraceLine(happened.at, happened.robot, event.kind, event.node, event.team,
                         event.params, event.detail, event.cause, event.barrier,
                         event.peer))


def run_trace(path: str) -> int:
    try:
        with open(path, encoding="utf-8") as source:
            trace = parse(source.read(), path)
        deps = os.path.join(os.path.dirname(trace.plan), "dependencies.xml")
        plan = load_plan(trace.plan, deps if os.path.exists(deps) else None)
    except (OSError, TraceError, PlanError) as error:
        print(f"bite_sim: {error}")
        return 2
    start = World(plan, list(trace.robots), any_answer=trace.methods == "any",
                  knowledge=trace.knowledge)
    start.start()
    shown: List[int] = [0]

    def show(world: World, words: str, always: bool = True) -> None:
        """The step's words and the events since the last shown (a step of the
        continuation that published nothing is not shown)."""
        if not always and len(world.happened) == shown[0]:
            return
        print(f"--- {words}")
        for happened in world.happened[shown[0]:]:
            print(story_line(happened))
        shown[0] = len(world.happened)

    print(f"replaying {path}: {trace.prop} on {' '.join(trace.robots)}")
    show(start, "start")
    try:
        world, found = replay(start, trace.steps, show)
    except TraceError as error:
        print(f"bite_sim: {path}: {error}")
        return 2
    if found is None:
        print("--- the fault-free continuation (steps that publish nothing not shown)")
        found = liveness(world, HORIZON, lambda w, words: show(w, words, always=False))
    if found is None:
        print(f"OK: {path} no longer breaks '{trace.prop}'")
        return 0
    print(f"VIOLATION {found[0]}: {found[1]}")
    print(f"FAILED: {path} breaks '{found[0]}'")
    return 1

