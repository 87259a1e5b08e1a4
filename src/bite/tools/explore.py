"""`bite_explore`: every interleaving of a plan's run on a few robots, to a bound.

    bite_explore [PLAN_OR_PACKAGE] [--robots N] [--depth D] [--losses K] [--kills K]
                 [--duplicates K] [--restarts K] [--budget SECONDS] [--horizon SECONDS]
                 [--transport udp|topic] [--methods standard|any] [--knowledge]
                 [--trace FILE]

Runs the real engines (bite.engine, what BITE.py runs) of N robots for the plan (a
plan.xml, beside its dependencies.xml, or a package folder; bite's own sample without
one), with the standard Allocate/Vote methods (a method the plan names that bite does
not have, and with `--methods any` every method, answered every way its contract allows:
bite.explore.answers), and explores breadth first every order
in which their messages can arrive, their calls be answered, their behaviours finish and
their deadlines come, and up to K lost (or duplicated) messages and K killed (or restarted) robots
(bite.explore.explorer
says what is checked). With `--knowledge` each robot runs its knowledge base too (the
real one, bite.knowledge.base), its behaviours also tell what they find (the keys
dependencies.xml names), and the knowledge properties are checked: each version comes
to every teammate's knowledge base that must have it, and to each behaviour once. The first violation is shortened to the fewest steps that still
break its property and printed (and written to FILE for `bite_sim --replay FILE`); the
others are counted by property. The last line:

    explored S states (T transitions, depth D): V violations

Exits 0 iff V is 0 (2 for a plan or bounds it cannot take).
"""
from __future__ import annotations

import argparse
import collections
import os
from typing import List, Optional

from bite.explore.explorer import Bounds, Report, explore
from bite.explore.trace import Trace, shorten
from bite.explore.world import World
from bite.plan.model import PlanError, load_plan, package_plan_paths
from bite.tools.ownfiles import package_dir


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bite_explore", description=__doc__.split("\n")[0])
    parser.add_argument("plan", nargs="?", default="",
                        help="a plan.xml or a package folder (default: bite's sample)")
    parser.add_argument("--robots", type=int, default=2, help="team size (2-4)")
    parser.add_argument("--depth", type=int, default=30, help="steps from the start")
    parser.add_argument("--losses", type=int, default=0, help="messages lost on a path")
    parser.add_argument("--kills", type=int, default=0, help="robots killed on a path")
    parser.add_argument("--duplicates", type=int, default=0,
                        help="messages duplicated on a path")
    parser.add_argument("--restarts", type=int, default=0,
                        help="dead robots started again on a path")
    parser.add_argument("--budget", type=float, default=60.0, help="seconds of exploring")
    parser.add_argument("--horizon", type=float, default=120.0,
                        help="virtual seconds the team has to finish, fault-free, from "
                             "a state left unexpanded")
    parser.add_argument("--transport", choices=("udp", "topic"), default="udp",
                        help="udp: messages arrive in any order; topic: each link in the "
                             "order sent (TCP)")
    parser.add_argument("--methods", choices=("standard", "any"), default="standard",
                        help="answer Allocate/Vote by bite's standard methods (a plan's "
                             "own are answered every way the contract allows), or every "
                             "method every way")
    parser.add_argument("--knowledge", action="store_true",
                        help="run each robot's knowledge base as well, and check that "
                             "every fact version reaches who needs it, once")
    parser.add_argument("--trace", default="", metavar="FILE",
                        help="write the first violation's steps here (bite_sim --replay)")
    return parser


def plan_paths(given: str) -> tuple:
    if not given:
        return package_plan_paths(package_dir())
    if os.path.isdir(given):
        return package_plan_paths(given)
    deps = os.path.join(os.path.dirname(os.path.abspath(given)), "dependencies.xml")
    return given, deps if os.path.exists(deps) else None


def bounds_problem(args: argparse.Namespace) -> str:
    if not 2 <= args.robots <= 4:
        return "--robots takes 2 to 4 (the states of more do not fit a run)"
    if args.depth < 1 or min(args.losses, args.kills, args.duplicates, args.restarts) < 0:
        return "--depth takes 1 or more, --losses, --kills, --duplicates, --restarts 0 or more"
    if args.budget <= 0 or args.horizon <= 0:
        return "--budget and --horizon take a number of seconds above 0"
    return ""


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    problem = bounds_problem(args)
    if problem:
        print(f"bite_explore: {problem}")
        return 2
    try:
        paths = plan_paths(args.plan)
        plan = load_plan(*paths)
    except (PlanError, OSError) as error:
        print(f"bite_explore: {error}")
        return 2
    start = World(plan, [f"robot{i}" for i in range(1, args.robots + 1)],
                  any_answer=args.methods == "any", knowledge=args.knowledge)
    start.start()
    report = explore(start, Bounds(depth=args.depth, losses=args.losses, kills=args.kills,
                                   duplicates=args.duplicates, restarts=args.restarts,
                                   budget=args.budget, horizon=args.horizon,
                                   in_order=args.transport == "topic"),
                     first_only=False)
    if report.violations:
        _tell(start, report, os.path.abspath(paths[0]), args)
    if report.covered():
        print(f"(not covered: {report.covered()})")
    print(report.line(), flush=True)
    return 0 if not report.violations else 1


def _tell(start: World, report: Report, plan_path: str, args: argparse.Namespace) -> None:
    """The first violation, shortened, and how many of each property the rest are."""
    first = report.violations[0]
    steps = tuple(zip(first.steps, first.trace))
    short, found = shorten(start, steps, first.prop, args.horizon,
                           args.transport == "topic")
    prop, detail = found if found is not None else (first.prop, first.detail)
    print(f"VIOLATION {prop}: {detail}")
    print(f"  {len(short)} steps from the start (of {len(first.trace)} as found):")
    for number, (_step, words) in enumerate(short, 1):
        print(f"  {number:3}. {words}")
    if args.trace:
        trace = Trace(plan_path, start.team, prop, detail, short, args.methods,
                      args.knowledge)
        with open(args.trace, "w", encoding="utf-8") as out:
            out.write(trace.text())
        print(f"  written to {args.trace}: bite_sim --replay {args.trace}")
    counts = collections.Counter(v.prop for v in report.violations[1:])
    for name, count in sorted(counts.items()):
        print(f"  and {count} more of {name}")
