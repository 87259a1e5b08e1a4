"""bite_explore's reach on these cores: states, transitions and depth in a budget, for
the sample on 2, 3 and 4 robots with one loss and one kill, each run in a process of its
own (its peak memory measured as well).

    python3 bench/explore.py [--robots 2 3 4] [--budget 600] [--losses 1] [--kills 1]

Writes the `explore` rows of bench/results.json and RESULTS.md (one row per robots,
losses, kills and budget, replacing the one measured before).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from typing import List

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def one(robots: int, losses: int, kills: int, budget: float) -> dict:
    """One exploration in a child process, its report as a row."""
    code = (
        "import json, resource, sys\n"
        f"sys.path.insert(0, {os.path.join(ROOT, 'src')!r})\n"
        "from bite.explore.explorer import Bounds, explore\n"
        "from bite.explore.world import World\n"
        "from bite.plan.model import load_plan, package_plan_paths\n"
        f"plan = load_plan(*package_plan_paths({ROOT!r}))\n"
        f"world = World(plan, ['robot%d' % i for i in range(1, {robots} + 1)])\n"
        "world.start()\n"
        f"r = explore(world, Bounds(losses={losses}, kills={kills}, budget={budget}),\n"
        "            first_only=False)\n"
        "print(json.dumps(dict(states=r.states, transitions=r.transitions, depth=r.depth,\n"
        "    frontier=r.frontier, continued=r.continued, violations=len(r.violations),\n"
        "    complete=r.complete, line=r.line(), covered=r.covered(),\n"
        "    peak_mib=round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024))))\n")
    began = time.monotonic()
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    row = json.loads(done.stdout.strip().splitlines()[-1])
    row.update(robots=robots, losses=losses, kills=kills, budget=budget,
               took=round(time.monotonic() - began, 1),
               measured=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()))
    return row


def main(argv: List[str] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[2, 3, 4])
    parser.add_argument("--budget", type=float, default=600.0)
    parser.add_argument("--losses", type=int, default=1)
    parser.add_argument("--kills", type=int, default=1)
    args = parser.parse_args(argv)
    sys.path[:0] = [HERE, os.path.join(ROOT, "src")]
    from results import save_rows
    rows = []
    for robots in args.robots:
        row = one(robots, args.losses, args.kills, args.budget)
        print(f"{robots} robots: {row['line']} ({row['covered'] or 'all covered'}), "
              f"peak {row['peak_mib']} MiB", flush=True)
        rows.append(row)
    save_rows("explore", rows, ("robots", "losses", "kills", "budget"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
