"""Does the simulation predict ROS across a lossy link? `bench/sim_vs_ros.py` (not CI).

For every row of bench/netns_lossy.py in results.json (channel, masters, TCP cap, loss),
the same shape in the simulation, `--seeds` seeds of the 4-robot sample with robots 1-2
and 3-4 on two hosts, beside the ROS figures: the share of runs that finished as one team
and the median time over the same seed's clean run.

How a ROS row becomes a simulated one:
- udp: each datagram crossing the link is lost with the row's loss (`dropping`), once: a
  datagram needs no acknowledgement.
- topic: the link is TCP (`lossy`: stalls, in order) and a try is lost with 1 - (1 - p)^2,
  since a segment and its acknowledgement each cross the link once; with the cap the
  retransmission timeout stops at 1 s, without it (`--rto-cap off`) at Linux's 120 s,
  both with the thin-stream linear timeouts bite sets on every kernel.
- one master (on host a): host b's roslaunch calls the master across the link before it
  starts any node, each main node then makes calls of its own, and each behaviour it
  starts runs late by more (bite.sim.master: each call a TCP connection of its own,
  resent as Linux resends, capped as the row says); `--launch-calls`, `--start-calls`
  and `--spawn-calls` say how many, fitted to the ROS rows. A run is judged as
  bite_mission judges it: a robot whose main node had not started 30 s into the run
  never came up, and the mission ends once the others halted ("halted"); its time is
  from its first event to its last, as netns_lossy times a ROS run from its bag. With a
  master per host nothing but datagrams crosses, and no master is in the way.
- the time scale: test_netns runs the sample at time scale 3, and so does this, since
  the link's stalls and timeouts are seconds of the wall clock either way; a simulated
  run that has not ended within test_netns's 240 s counts as no end, as a ROS run would.

`python3 bench/sim_vs_ros.py --seeds 20` writes results.json's "sim_vs_ros" and RESULTS.md.
"""
from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from typing import Dict, List, Optional, Tuple

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "src"))

from lossy import pct, run_once  # noqa: E402
from lossy_table import netns_over_clean  # noqa: E402
from bite.sim.links import LINUX_RTO_MAX, NetConfig  # noqa: E402
from bite.sim.master import MasterLink  # noqa: E402

ROBOTS = 4
TIME_SCALE = 3.0                        # test_netns's (its launch's time_scale argument)
NETNS_LIMIT = 240.0                     # s test_netns waits for a mission's end
Shape = Tuple[str, str, int, int]      # transport, rto_cap, masters, loss (percent)
Calls = Tuple[int, int, int]   # calls to the master: host b's roslaunch's, a main node's,
                               # a behaviour's


def simulated(shape: Shape) -> Tuple[str, float, NetConfig]:
    """(link kind, the simulation's loss, its network) for one ROS row."""
    transport, cap, _masters, percent = shape
    p = percent / 100.0
    if transport == "udp":
        return "dropping", p, NetConfig()
    return "lossy", 1 - (1 - p) ** 2, NetConfig(rto_max=1.0 if cap == "on" else LINUX_RTO_MAX)


def master_of(shape: Shape, calls: Calls) -> Optional[MasterLink]:
    """One master on host a: what host b's robots (run_once names them) go through to
    reach it."""
    _transport, cap, masters, percent = shape
    if masters != 1 or not percent:
        return None
    return MasterLink(frozenset(), percent / 100.0, *calls,
                      rto_max=1.0 if cap == "on" else LINUX_RTO_MAX)


def _job(job: Tuple[Shape, int, Calls]) -> Tuple[Shape, int, Dict[str, object]]:
    shape, seed, calls = job
    kind, loss, net = simulated(shape)
    return shape, seed, run_once(ROBOTS, seed, loss, 0.0, kind, net, TIME_SCALE,
                                 master_of(shape, calls))


def _span(run: Dict[str, object]) -> float:
    """A run's time as bench/netns_lossy.py measures a ROS run's: from its first
    recorded event to its last (a team that waits for robots that never come up records
    nothing until it declares them failed)."""
    return float(run["time"]) - float(run["first_event"])  # type: ignore[arg-type]


def rows_for(shapes: List[Shape], seeds: int, ros: Dict[Shape, dict],
             calls: Calls = (MasterLink.launch_calls, MasterLink.start_calls,
                             MasterLink.spawn_calls)) -> List[dict]:
    jobs = [(shape, seed, calls) for shape in shapes for seed in range(1, seeds + 1)]
    clean_jobs = [(("udp", "on", 1, 0), seed, calls) for seed in range(1, seeds + 1)]
    with multiprocessing.Pool(min(2, os.cpu_count() or 1)) as pool:
        done = pool.map(_job, jobs + clean_jobs)
    clean = {seed: _span(run) for shape, seed, run in done if shape == ("udp", "on", 1, 0)}
    rows = []
    for shape in shapes:
        # judged as test_netns judges a ROS run: one that has not ended by its limit
        # has no end (slow or stuck), and no time
        judged = [(seed, run if run["time"] <= NETNS_LIMIT else {**run, "outcome": "no end"})
                  for s, seed, run in done if s == shape]
        runs = [run for _seed, run in judged]
        ratios = [_span(run) / clean[seed] for seed, run in judged
                  if run["outcome"] not in ("churn", "no end") and clean.get(seed)]
        them = ros[shape]
        rows.append({"transport": shape[0], "rto_cap": shape[1], "masters": shape[2],
                     "loss": shape[3], "seeds": seeds,
                     "sim_one_team": sum(1 for r in runs if r["outcome"] == "one team") /
                     len(runs),
                     "sim_over_clean": round(pct(ratios, 0.5) or 0.0, 2) or None,
                     "ros_runs": them["runs"],
                     "ros_one_team": them.get("one_team", round(them["one team"] *
                                                               them["runs"])) / them["runs"],
                     "ros_over_clean": them.get("over_clean"),
                     **({"master_calls": list(calls)} if shape[2] == 1 else {}),
                     "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())})
    return rows


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--no-save", action="store_true")
    parser.add_argument("--launch-calls", type=int, default=MasterLink.launch_calls,
                        help="host b's roslaunch's calls to the master before any node")
    parser.add_argument("--start-calls", type=int, default=MasterLink.start_calls,
                        help="a main node's calls to the master before it starts")
    parser.add_argument("--spawn-calls", type=int, default=MasterLink.spawn_calls,
                        help="a behaviour start's calls to the master")
    parser.add_argument("--only", default="", help="only the rows of this channel and "
                        "masters, e.g. udp:1 (with --no-save: to fit the calls)")
    args = parser.parse_args(argv)
    from results import load_results, replace_rows, save_results
    results = load_results()
    ros: Dict[Shape, dict] = {}
    for row in results.get("netns_lossy", []):
        shape = (row.get("transport", "topic"), row.get("rto_cap", "on"),
                 int(row.get("masters", 1)), int(row["loss"]))
        ros[shape] = row
    for row in ros.values():                # over clean where the ROS row lacks it
        if row.get("over_clean") is None:
            row["over_clean"] = netns_over_clean(row, list(ros.values()))
    shapes = sorted(s for s in ros if s[3] > 0 and (
        not args.only or f"{s[0]}:{s[2]}" == args.only))
    rows = rows_for(shapes, args.seeds, ros,
                    (args.launch_calls, args.start_calls, args.spawn_calls))
    for row in rows:
        print(row, flush=True)
    if not args.no_save:
        kept = results.setdefault("sim_vs_ros", [])
        for row in rows:
            replace_rows(kept, row, ("transport", "rto_cap", "masters", "loss"))
        save_results(results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
