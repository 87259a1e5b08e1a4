"""`bite_check plan.xml [dependencies.xml]`: every problem of a plan, or its picture.

Exits 1 when there is an error, 0 for a valid plan (warnings are printed but allowed).
Without a dependencies file argument, a dependencies.xml next to plan.xml is checked too.
With `--explore [SECONDS]` a valid plan is then run on two robots in every interleaving
bite_explore reaches in that time (20 s unless told): a violation exits 1.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
from typing import List, Optional

from bite.plan.model import ERROR, check_plan
from bite.plan.dot import plan_to_dot
from bite.tools.explore import main as explore_main

EXPLORE_SECONDS = 20.0


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="bite_check", description=__doc__.split("\n")[0])
    parser.add_argument("plan")
    parser.add_argument("dependencies", nargs="?")
    parser.add_argument("--dot", action="store_true", help="print the plan as Graphviz")
    parser.add_argument("--png", metavar="FILE", help="draw the plan into a PNG (Graphviz)")
    parser.add_argument("--explore", type=float, nargs="?", const=EXPLORE_SECONDS,
                        default=None, metavar="SECONDS",
                        help="then run it on two robots in every interleaving reached in "
                             f"SECONDS ({EXPLORE_SECONDS:g} unless told; bite_explore)")
    args = parser.parse_args(argv)
    deps = args.dependencies
    if deps is None:
        sibling = os.path.join(os.path.dirname(os.path.abspath(args.plan)), "dependencies.xml")
        deps = sibling if os.path.exists(sibling) else None
    plan, problems = check_plan(args.plan, deps)
    for problem in problems:
        print(problem, file=sys.stderr if args.dot else sys.stdout)
    errors = sum(1 for p in problems if p.severity == ERROR)
    if plan is None:
        print(f"{args.plan}: {errors} error(s), {len(problems) - errors} warning(s)",
              file=sys.stderr if args.dot else sys.stdout)
        return 1
    if args.dot:
        print(plan_to_dot(plan), end="")
    if args.png:
        dot = shutil.which("dot")
        if dot is None:
            print("bite_check: --png needs Graphviz's 'dot' (apt-get install graphviz)",
                  file=sys.stderr)
            return 2
        subprocess.run([dot, "-Tpng", "-o", args.png], input=plan_to_dot(plan), text=True,
                       check=True)
    if not args.dot:
        print(f"{args.plan}: valid, {len(plan.nodes)} nodes, root '{plan.root}'"
              + (f", {len(problems)} warning(s)" if problems else ""))
    if args.explore is not None:
        print(f"exploring: bite_explore {args.plan} --robots 2 --budget {args.explore:g}",
              flush=True)
        return explore_main([args.plan, "--robots", "2", "--budget", str(args.explore)])
    return 0
