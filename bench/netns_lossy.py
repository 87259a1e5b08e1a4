"""What a bad link between two hosts costs on ROS: `bench/netns_lossy.py` (root, not CI).

test/ros/test_netns.py's set-up (two network namespaces joined by a veth pair, the ROS
master and robots 1-2 on host a, robots 3-4 on host b, each node on its host's ROS_IP)
runs the 4-robot sample at time scale 3, on a clean link and with 20, 30 and 40 % of the
packets crossing the link dropped on the way into each host (nftables), `--runs` times
each. Each run is classified as test_netns judges it:

- "one team": every robot halted with plan finished, and they took the same last
  decision (a robot a stall kept out of the last decisions may finish apart, as designed);
- "apart": every robot finished the plan, but not as one team;
- "halted": a robot halted otherwise, or never said how it halted;
- "churn": the mission did not end within test_netns's 240 s.

Figures per run, from the bag bite_mission recorded (a lossy link also drops some of the
recorder's own messages, so the counts are at least what happened): time from the first
to the last recorded event, merges (distinct merge barriers), declarations (FAILURE
events that declare a teammate failed) and READYs per decision (team-channel READYs over
DECISION events), and the barriers decided two ways (`bite.runs.story.check_agreement`: members
of one barrier took different decisions, as when a stall kept one member's READY from
the others while theirs reached it: it decides with them, they without it, and it merges
back later; bite_mission says FAILED for such a run). `python3 bench/netns_lossy.py --runs 5` writes the rows into
bench/results.json ("netns_lossy") and bench/RESULTS.md.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "test", "ros"))
sys.path.insert(0, os.path.join(ROOT, "src"))

import test_netns as netns  # noqa: E402
from lossy_table import netns_over_clean  # noqa: E402
from bite.runs.story import check_agreement  # noqa: E402

LOSSES = (0, 20, 30, 40)


def classify(verdict: Optional[str], out: str, home: Path) -> str:
    if verdict is None:
        return "churn"
    try:
        netns.finished_as_one_team(out, home)
        return "one team"
    except AssertionError:
        halts, _apart = netns.halts_in_logs(home)
        finished = all(halts.get(r) == "plan finished" for r in netns.ROBOTS)
        return "apart" if finished else "halted"


def figures(run) -> Dict[str, float]:
    events = run.events
    decisions = sum(1 for e in events if e.kind == "DECISION")
    readys = sum(1 for m in run.team if m.kind == "READY")
    return {"time": (max(e.stamp for e in events) - min(e.stamp for e in events))
            if events else 0.0,
            "merges": len({e.barrier for e in events if e.kind == "MERGE" and e.node}),
            "declarations": sum(1 for e in events if e.kind == "FAILURE" and
                                "declared failed" in e.detail),
            "readys_per_decision": readys / decisions if decisions else 0.0,
            "two_ways": len({p.split()[1] for p in check_agreement(events)})}


def one_run(percent: int, scratch: Path, index: int, transport: str = "topic",
            rto_cap: str = "on", masters: int = 1) -> Dict[str, object]:
    name = f"{transport}-cap{rto_cap}-m{masters}-loss{percent}-{index}"
    began = time.monotonic()
    with netns.two_hosts() as hosts:
        hosts.extra_env["BITE_TCP_RTO_CAP"] = rto_cap
        if percent:
            hosts.lossy(percent)
        verdict, run, out = None, None, ""
        try:
            verdict, run, out = netns.mission(hosts, scratch, name, transport=transport,
                                              masters=masters)
        except AssertionError as failed:
            out = str(failed)
        finally:
            hosts.stop_all()
    row: Dict[str, object] = {"outcome": classify(verdict, out, scratch / name),
                              "wall": time.monotonic() - began}
    row.update(figures(run) if run is not None else
               {"time": None, "merges": None, "declarations": None,
                "readys_per_decision": None, "two_ways": None})
    return row


def median(values: List[float]) -> Optional[float]:
    values = sorted(v for v in values if v is not None)
    return round(values[len(values) // 2], 2) if values else None


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--loss", type=int, action="append", help="percent (repeatable)")
    parser.add_argument("--transport", choices=("topic", "udp"), default="topic",
                        help="the team channel (robot.launch's transport)")
    parser.add_argument("--rto-cap", choices=("on", "off"), default="on",
                        help="off: bite does not set TCP_RTO_MAX_MS, as on every kernel "
                        "before Linux 6.15 (BITE_TCP_RTO_CAP=off)")
    parser.add_argument("--masters", type=int, choices=(1, 2), default=1,
                        help="2: each host its own ROS master (needs --transport udp; "
                        "the robots find each other through a roster)")
    parser.add_argument("--json", metavar="FILE", help="also write the rows to FILE")
    parser.add_argument("--no-save", action="store_true")
    parser.add_argument("--keep", metavar="DIR", help="leave each run's logs and bag in "
                        "DIR (default: a temporary folder, removed at the end)")
    args = parser.parse_args(argv)
    if args.masters > 1 and args.transport != "udp":
        parser.error("a master per host needs --transport udp (the team topic is a topic "
                     "of one master)")
    why = netns.why_not()
    if why or not shutil.which("nft"):
        print(f"netns_lossy: cannot run here: {why or 'no nft (nftables)'}", file=sys.stderr)
        return 2
    rows = []
    scratch = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="bite_netns_"))
    scratch.mkdir(parents=True, exist_ok=True)
    for percent in args.loss or LOSSES:
        runs = [one_run(percent, scratch, i, args.transport, args.rto_cap, args.masters)
                for i in range(args.runs)]
        for r in runs:
            print(f"{args.transport}, cap {args.rto_cap}, loss {percent} %: {r}", flush=True)
        row = {"transport": args.transport, "rto_cap": args.rto_cap, "masters": args.masters,
               "loss": percent, "runs": len(runs),
               "one_team": sum(1 for r in runs if r["outcome"] == "one team"),
               "two_ways": sum(1 for r in runs if r["two_ways"]),
               **{k: sum(1 for r in runs if r["outcome"] == k) / len(runs)
                  for k in ("one team", "apart", "halted", "churn")},
               **{f"{k}_p50": median([r[k] for r in runs])
                  for k in ("time", "merges", "declarations", "readys_per_decision")},
               "two_ways_runs": sum(1 for r in runs if r["two_ways"]) / len(runs),
               "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
        rows.append(row)
    sys.path.insert(0, HERE)
    from results import load_results, save_rows
    for row in rows:
        row["over_clean"] = netns_over_clean(row, rows + load_results().get("netns_lossy", []))
        print(row, flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")
    if not args.no_save:
        save_rows("netns_lossy", rows, ("transport", "rto_cap", "masters", "loss"))
    if not args.keep:
        shutil.rmtree(scratch, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
