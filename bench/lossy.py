"""What a bad link between two hosts costs the team, in the simulation: `bench/lossy.py`.

The sample mission on 4, 6 and 8 simulated robots split over two hosts (the first half and
the rest, as `bite_sim --tcp-loss` and test_netns do), the link between them lossy under
TCP (bite.sim.links: nothing lost, stalls behind retransmissions, in order, retransmitting
as bite.ros.link.sockets sets the team topic's connections on Linux 6.15 and later) at 10-40 %
packet loss, or clean but silent one way (host a's messages do not reach host b) for 5, 15
or 30 s from a moment drawn per seed in the first minute, when the team is at one of its
first barriers or between them. Each run is classified:

- "one team": every robot finished the plan (cause plan_finished), none because half the
  team had finished without it, and the robots' last decisions are one barrier's;
- "apart": every robot finished the plan, some of them because half the team or more had
  finished it while they were apart (as designed: docs/failures.md, "Healed"), and the
  robots that ended it by a decision of their own took the same one;
- "two parts": every robot halted ok, and robots ended the plan by different decisions
  of their own (two parts each ran it to its end);
- "halted": some robot halted not ok, or for another reason than the plan's end (or died);
- "churn": not every robot halted within the virtual time limit.

Per cell: those shares; the median and p95 time to finish over the same seed's clean run;
and per run, medians of: merges (distinct merge barriers decided), declarations (a robot
declared a teammate failed), READYs sent per decision. Not CI: a sweep of many seeds takes
tens of minutes on two cores. `python3 bench/lossy.py --seeds 100` writes the figures into
bench/results.json ("lossy") and the table into bench/RESULTS.md; `--robots 6 --loss 0.4
--seeds 5` measures one cell alone (kept beside the others).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import multiprocessing
import os
import random
import sys
import time
from typing import Dict, List, Optional, Tuple

HERE = os.path.dirname(os.path.realpath(__file__))
# --src TREE: measure another tree's bite (a worktree of an earlier commit), as
# bench/engine_cpu.py does; the plan and behaviours are always this tree's sample
_SRC = next((sys.argv[i + 1] for i, a in enumerate(sys.argv[:-1]) if a == "--src"), None)
sys.path.insert(0, os.path.join(_SRC or os.path.dirname(HERE), "src"))

from bite.team import causes  # noqa: E402
from bite.runs.story import STARTUP  # noqa: E402
from bite.sim.faults import Fault  # noqa: E402
from bite.plan.model import load_plan, package_plan_paths  # noqa: E402
from bite.sim.links import NetConfig  # noqa: E402
from bite.sim.master import MasterLink  # noqa: E402
from bite.sim.simulation import Simulation  # noqa: E402
from bite.tools.ownfiles import package_dir, program  # noqa: E402
from bite.tools.sim import BehaviorClasses  # noqa: E402

LIMIT = 3600.0          # virtual seconds a run may take (bite_sim's)
LOSSES = (0.1, 0.2, 0.3, 0.4)
SILENCES = (5.0, 15.0, 30.0)
SIZES = (4, 6, 8)
OUTCOMES = ("one team", "apart", "two parts", "halted", "churn")


def run_once(robots: int, seed: int, loss: float, silence: float, kind: str = "lossy",
             net: Optional[NetConfig] = None, time_scale: float = 1.0,
             master: Optional[MasterLink] = None) -> Dict[str, object]:
    """One simulated run: its outcome and figures. `kind`: the link between the hosts
    under TCP (`lossy`) or carrying datagrams (`dropping`); `net`: the network otherwise
    (NetConfig's defaults: TCP as bite sets it on Linux 6.15+); `master`: the ROS master
    on host a (bite.sim.master), its far robots set here to host b's, or none in the
    way."""
    plan = load_plan(*package_plan_paths(package_dir()))
    names = [f"robot{i}" for i in range(1, robots + 1)]
    behaviors = BehaviorClasses(program("BehaviorLauncher.py"))
    host_a, host_b = names[:robots // 2], names[robots // 2:]
    sim = Simulation(plan, names, seed=seed, behaviors=behaviors, net=net or NetConfig(),
                     time_scale=time_scale,
                     master=None if master is None else
                     dataclasses.replace(master, far=frozenset(host_b)))
    if loss:
        Fault(kind, tuple(host_a), 0.0, LIMIT, loss).apply(sim)
    if silence:
        start = random.Random(seed).uniform(0.0, 60.0)
        for sender in host_a:
            for receiver in host_b:
                sim.cut(sender, receiver, start, start + silence)
    began = time.perf_counter()
    sim.run(until=LIMIT)
    return {"outcome": outcome(sim), "time": finish_time(sim),
            # the first event (bench/netns_lossy.py times a ROS run from its bag's first)
            "first_event": min((t.time for t in sim.trace), default=0.0),
            "merges": len({t.barrier for t in sim.trace if t.kind == "MERGE" and t.node}),
            "declarations": sum(1 for t in sim.trace
                                if t.kind == "FAILURE" and "declared failed" in t.detail),
            "readys_per_decision": readys_per_decision(sim),
            "wall": time.perf_counter() - began}


def came_up(sim: Simulation) -> List[str]:
    """The robots bite_mission waits for: those whose main node started within STARTUP
    seconds (with one master across the link, the others were still registering with
    it), and any that started before those had all halted (it is back, and waited for)."""
    end = STARTUP
    while True:
        up = [name for name, r in sim.robots.items()
              if r.first_started is not None and r.first_started <= end]
        last = max((sim.robots[n].halted_at if sim.robots[n].halted is not None
                    else math.inf for n in up), default=end)
        if last <= end or last == math.inf:
            return up
        end = last


def outcome(sim: Simulation) -> str:
    """As test_netns judges a ROS run from bite_mission's verdict: a robot that never
    came up ends the mission once the others halted, and the run is "halted" (that
    robot never said how it halted); "churn" when the robots that came up did not halt."""
    up = [sim.robots[name] for name in came_up(sim)]
    missing = len(up) < len(sim.robots)
    halts = [r.halted for r in up]
    if any(h is None for h in halts) and all(r.alive for r in up):
        return "churn"
    if missing or any(h is None or not h.ok for h in halts):
        return "halted"
    if any(h.cause != causes.PLAN_FINISHED for h in halts):
        return "halted"
    joined = {t.robot for t in sim.trace if t.cause == causes.FINISHED_APART}
    last: Dict[str, Tuple[str, Tuple[str, ...]]] = {}
    for line in sim.trace:
        if line.kind == "DECISION":
            last[line.robot] = (line.barrier, tuple(line.team))
    if len(set(last.values())) <= 1:
        return "one team"
    own = {decision for robot, decision in last.items() if robot not in joined}
    return "apart" if len(own) <= 1 else "two parts"


def finish_time(sim: Simulation) -> float:
    """When the last robot that came up halted (bite_mission's end), else the run's."""
    up = came_up(sim)
    times = [sim.robots[n].halted_at for n in up if sim.robots[n].halted is not None]
    return max(times) if times and len(times) == len(up) else sim.now


def readys_per_decision(sim: Simulation) -> float:
    readys = sum(r.engine.counters.sent.get("READY", 0) for r in sim.robots.values())
    decisions = sum(1 for t in sim.trace if t.kind == "DECISION")
    return readys / decisions if decisions else 0.0


def _job(args: Tuple[int, int, float, float]) -> Tuple[Tuple[int, int, float, float], dict]:
    return args, run_once(*args)


def pct(values: List[float], q: float) -> Optional[float]:
    if not values:
        return None
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(q * (len(ordered) - 1))))]


def cell(runs: List[dict], clean: Dict[int, float]) -> Dict[str, object]:
    """One row of the table from its runs (each with its seed's clean time)."""
    shares = {kind: sum(1 for r in runs if r["outcome"] == kind) / len(runs)
              for kind in OUTCOMES}
    ratios = [r["time"] / clean[r["seed"]] for r in runs
              if r["outcome"] != "churn" and clean.get(r["seed"])]
    ended = [r["time"] for r in runs if r["outcome"] != "churn"]
    median = {key: pct([float(r[key]) for r in runs], 0.5)
              for key in ("merges", "declarations", "readys_per_decision")}
    return {"runs": len(runs), **shares,
            "time_over_clean_p50": pct(ratios, 0.5), "time_over_clean_p95": pct(ratios, 0.95),
            "time_p50": pct([r["time"] for r in runs], 0.5),
            "time_over_clean_max": max(ratios, default=None),
            "time_max": max(ended, default=None),
            **{f"{key}_p50": value for key, value in median.items()},
            "wall_s": round(sum(r["wall"] for r in runs), 1)}


def sweep(sizes: List[int], losses: List[float], silences: List[float], seeds: int,
          workers: int) -> List[dict]:
    jobs = [(n, s, 0.0, 0.0) for n in sizes for s in range(1, seeds + 1)]
    jobs += [(n, s, loss, 0.0) for n in sizes for loss in losses for s in range(1, seeds + 1)]
    jobs += [(n, s, 0.0, quiet) for n in sizes for quiet in silences
             for s in range(1, seeds + 1)]
    by_case: Dict[Tuple[int, float, float], List[dict]] = {}
    with multiprocessing.Pool(workers) as pool:
        for (n, seed, loss, quiet), got in pool.imap_unordered(_job, jobs):
            by_case.setdefault((n, loss, quiet), []).append({"seed": seed, **got})
    rows = []
    for (n, loss, quiet), runs in sorted(by_case.items()):
        if not loss and not quiet:
            continue
        clean = {r["seed"]: r["time"] for r in by_case[(n, 0.0, 0.0)]}
        rows.append({"robots": n, "loss": loss, "silence": quiet, **cell(runs, clean),
                     "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())})
    for n in sizes:
        clean_runs = by_case[(n, 0.0, 0.0)]
        rows.append({"robots": n, "loss": 0.0, "silence": 0.0,
                     **cell(clean_runs, {r["seed"]: r["time"] for r in clean_runs}),
                     "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())})
    return rows


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--robots", type=int, action="append")
    parser.add_argument("--loss", type=float, action="append")
    parser.add_argument("--silence", type=float, action="append")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--no-save", action="store_true", help="print only")
    parser.add_argument("--src", help="a tree whose src/bite to measure (implies --no-save)")
    args = parser.parse_args(argv)
    losses = args.loss if args.loss is not None else ([] if args.silence else list(LOSSES))
    silences = args.silence if args.silence is not None else \
        ([] if args.loss else list(SILENCES))
    rows = sweep(args.robots or list(SIZES), losses, silences, args.seeds, args.workers)
    for row in rows:
        print(row)
    if not args.no_save and not args.src:
        sys.path.insert(0, HERE)
        from results import save_rows
        save_rows("lossy", rows, ("robots", "loss", "silence"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
