"""`bite_explore`: every interleaving of a plan's run on a few robots, to a bound.

    bite_explore [PLAN_OR_PACKAGE] [--robots N] [--depth D] [--losses K] [--kills K]
                 [--budget SECONDS]

Runs the real engines (bite.engine, what BITE.py runs) of N robots for the plan (a
plan.xml, beside its dependencies.xml, or a package folder; bite's own sample without
one), with the standard Allocate/Vote methods, and explores breadth first every order
in which their messages can arrive, their calls be answered and their deadlines come,
and up to K lost messages and K killed robots (bite.explore.explorer says what is
checked). Prints each violation with the steps that lead to it, and last:

    explored S states (T transitions, depth D): V violations

Exits 0 iff V is 0 (2 for a plan it cannot read).
"""
from __future__ import annotations

import argparse
import os
from typing import List, Optional

from bite.explore.explorer import Bounds, explore
from bite.explore.world import World
from bite.plan.model import PlanError, load_plan, package_plan_paths
from bite.tools.ownfiles import package_dir

HERE = os.path.dirname(os.path.abspath(__file__))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bite_explore", description=__doc__.split("\n")[0])
    parser.add_argument("plan", nargs="?", default="",
                        help="a plan.xml or a package folder (default: bite's sample)")
    parser.add_argument("--robots", type=int, default=2, help="team size (2-4)")
    parser.add_argument("--depth", type=int, default=30, help="steps from the start")
    parser.add_argument("--losses", type=int, default=0, help="messages lost on a path")
    parser.add_argument("--kills", type=int, default=0, help="robots killed on a path")
    parser.add_argument("--budget", type=float, default=60.0, help="seconds of exploring")
    return parser


def plan_paths(given: str) -> tuple:
    if not given:
        return package_plan_paths(package_dir())
    if os.path.isdir(given):
        return package_plan_paths(given)
    deps = os.path.join(os.path.dirname(os.path.abspath(given)), "dependencies.xml")
    return given, deps if os.path.exists(deps) else None


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    if not 2 <= args.robots <= 4:
        print("bite_explore: --robots takes 2 to 4 (the states of more do not fit a run)")
        return 2
    if args.depth < 1 or args.losses < 0 or args.kills < 0 or args.budget <= 0:
        print("bite_explore: --depth takes 1 or more, --losses and --kills 0 or more, "
              "--budget a number of seconds above 0")
        return 2
    try:
        plan = load_plan(*plan_paths(args.plan))
    except (PlanError, OSError) as error:
        print(f"bite_explore: {error}")
        return 2
    world = World(plan, [f"robot{i}" for i in range(1, args.robots + 1)])
    world.start()
    report = explore(world, Bounds(depth=args.depth, losses=args.losses, kills=args.kills,
                                   budget=args.budget), first_only=False)
    for violation in report.violations:
        print(f"VIOLATION {violation.prop}: {violation.detail}")
        for number, step in enumerate(violation.trace, 1):
            print(f"  {number:3}. {step}")
    if not report.complete:
        print("(the budget ended it: states within the depth bound were left unexplored)")
    print(report.line(), flush=True)
    return 0 if not report.violations else 1
