"""`bite_check plan.xml [dependencies.xml]`: every problem of a plan, or its picture.

Exits 1 when there is an error, 0 for a valid plan (warnings are printed but allowed).
Without a dependencies file argument, a dependencies.xml next to plan.xml is checked too.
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


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="bite_check", description=__doc__.split("\n")[0])
    parser.add_argument("plan")
    parser.add_argument("dependencies", nargs="?")
    parser.add_argument("--dot", action="store_true", help="print the plan as Graphviz")
    parser.add_argument("--png", metavar="FILE", help="draw the plan into a PNG (Graphviz)")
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
    return 0
