#!/usr/bin/env python3
"""`make bench`: BITE on real ROS against the floor of this machine.

Every scenario runs on its own private master (roslaunch -p PORT, launch XML fed on stdin)
and is measured by a probe process inside that master, which prints one JSON object.
Figures (p50/p95 and sample counts) go to bench/results.json and bench/RESULTS.md.

  floor      one-hop latency of a small message between two processes (ping-pong / 2)
  exchange N the messages of one decision alone, by processes that do nothing else; with
             --rounds, those of the whole architecture; with --cheapest, at the lowest
             cost any implementation could reach (bench/exchange.py)
  team N     the toggle plan (bench/plans/toggle.xml) on N robots: decision latency from
             the fact that ends an entry (stamped where made) to every robot's DECISION;
             start latency from each robot's DECISION to its new process in run() (the
             slowest robot of the transition); team messages per transition and per
             knowledge update; how busy the cores were while the team decided
  decisions  the whole-architecture floor and the team with 2 pre-started launchers, for
             2, 4 and 8 robots in one run: latency and CPU per decision by kind of process
             (bench/cpu.py); alone it updates those rows of results.json and RESULTS.md
  few        bench/plans/few.xml on 8 robots: a key only 2 of them need; FACT messages and
             recipients per update against the robots interested at the time (from the
             plan and each robot's running entries); alone it updates its part
  idle       CPU of one robot's processes while it monitors a plan that does not change
  scale N    the sample mission at a high time scale, --runs times: runs completed, wall
             time, peak memory
  memory N   the sample mission with 2 pre-started launchers per robot: the proportional
             set size (PSS) of each robot's processes, by kind (bench/memory.py); alone
             (`bench.py memory`) it updates that part of results.json and RESULTS.md

This file is the command line. Next to it: common.py (what every scenario shares),
scenarios.py (each scenario on its private master), probes.py (what runs inside one and
measures), results.py (the two files and the report); cpu.py, memory.py and exchange.py
(CPU by kind of process, memory by kind, the floor's processes).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)     # the modules next to this file, also when imported
import memory  # noqa: E402  (bench/memory.py and the others, next to this file)
from common import Scenario, free_port  # noqa: E402
from scenarios import (EXCHANGE_VARIANTS, MEMORY_PRESTARTS, exchange_flags,
                       original_reference, run_few, run_idle, run_memory, run_scale_runs,
                       run_team)  # noqa: E402
from probes import (probe_exchange, probe_few, probe_floor, probe_idle, probe_team,
                    run_echo)  # noqa: E402
from results import RESULTS_MD, load_results, render, replace_rows, save_results  # noqa: E402


def main_decisions(args: argparse.Namespace) -> int:
    """Only the decision scenarios that the goals compare: for each team size, the
    whole-architecture floor and the team with pre-started launchers, each with its CPU
    per decision by kind of process (bench/cpu.py), in one run; their rows of
    results.json are replaced and RESULTS.md written again."""
    results = load_results()
    one_hop = (results["floor"].get("one_hop_ms") or {}).get("p50")
    for n in args.robots:
        # the floor over the topic, and with --transport udp the same over datagrams
        for transport in ("topic",) if args.transport == "topic" else ("topic", "udp"):
            scenario = Scenario("<launch/>", free_port())
            time.sleep(2.0)
            floor = scenario.probe("probe-exchange", str(n), str(args.transitions),
                                   *exchange_flags(True, False, transport=transport))
            scenario.close()
            print("exchange", json.dumps(floor), flush=True)
            replace_rows(results["exchange"], floor,
                         ("robots", "rounds", "cheapest", "transport"))
        figures = run_team(n, args.prestart, args.observed, args.transitions, args.pause,
                           args.transport)
        p50 = (figures.get("decision_latency_ms") or {}).get("p50")
        if one_hop and p50:
            figures["decision_latency_p50_in_floors"] = round(p50 / one_hop, 1)
        figures["date"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
        print("team", n, json.dumps(figures), flush=True)
        replace_rows(results["team"], figures, ("robots", "prestart", "transport"))
    save_results(results)
    return 0

def main_few(args: argparse.Namespace) -> int:
    """Only the few-interested scenario: its part of results.json, and RESULTS.md."""
    results = load_results()
    results["few"] = run_few(args.robots, args.updates, args.pause)
    print("few", json.dumps(results["few"]), flush=True)
    save_results(results)
    return 0

def main_idle(args: argparse.Namespace) -> int:
    """Only the idle scenario: its part of results.json, and RESULTS.md."""
    results = load_results()
    results["idle"] = run_idle(args.seconds)
    print("idle", json.dumps(results["idle"]), flush=True)
    save_results(results)
    return 0

def main_scale(args: argparse.Namespace) -> int:
    """Only the scale runs of these team sizes: their rows of results.json replaced, and
    RESULTS.md written again."""
    results = load_results()
    for n in args.robots:
        figures = run_scale_runs(n, args.time_scale, args.timeout, args.runs)
        print("scale", json.dumps(figures), flush=True)
        replace_rows(results["scale"], figures, ("robots",))
    results["scale"].sort(key=lambda row: row["robots"])
    save_results(results)
    return 0

def main_memory(args: argparse.Namespace) -> int:
    """Only the memory scenarios: their part of results.json, and RESULTS.md again."""
    results = load_results()
    results["memory"] = [run_memory(n, prestart, args.time_scale, args.timeout)
                         for n in args.robots for prestart in args.prestart]
    results["memory_rospy_floor_mib"] = round((memory.rospy_floor() or 0) / 2**20, 1)
    for figures in results["memory"]:
        print("memory", json.dumps(figures), flush=True)
    save_results(results)
    return 0

def main_all(args: argparse.Namespace) -> int:
    results: dict = {"machine": {"host": platform.node(), "cpus": os.cpu_count(),
                                 "python": platform.python_version(),
                                 "kernel": platform.release()},
                     "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")}
    port = free_port()
    floor = Scenario("<launch/>", port)
    time.sleep(2.0)
    results["floor"] = floor.probe("probe-floor", str(args.samples))
    floor.close()
    print("floor", json.dumps(results["floor"]), flush=True)
    results["exchange"] = []
    for n, (rounds, cheapest) in [(n, v) for n in args.team for v in EXCHANGE_VARIANTS]:
        scenario = Scenario("<launch/>", free_port())
        time.sleep(2.0)
        results["exchange"].append(scenario.probe("probe-exchange", str(n),
                                                  str(args.transitions),
                                                  *exchange_flags(rounds, cheapest)))
        scenario.close()
        print("exchange", json.dumps(results["exchange"][-1]), flush=True)
    results["team"] = []
    one_hop = (results["floor"].get("one_hop_ms") or {}).get("p50")
    for n, prestart in [(n, p) for n in args.team for p in args.prestart]:
        figures = run_team(n, prestart, args.observed, args.transitions, args.pause)
        p50 = (figures.get("decision_latency_ms") or {}).get("p50")
        if one_hop and p50:
            figures["decision_latency_p50_in_floors"] = round(p50 / one_hop, 1)
        results["team"].append(figures)
        print("team", n, json.dumps(figures), flush=True)
    results["few"] = run_few(8, 20, 0.3)
    print("few", json.dumps(results["few"]), flush=True)
    results["idle"] = run_idle(args.idle_seconds)
    print("idle", json.dumps(results["idle"]), flush=True)
    results["scale"] = []
    for n in args.scale:
        figures = run_scale_runs(n, args.scale_time_scale, args.scale_timeout,
                                 args.scale_runs)
        results["scale"].append(figures)
        print("scale", json.dumps(figures), flush=True)
    results["memory"] = [run_memory(n, prestart, args.scale_time_scale, args.scale_timeout)
                         for n in args.memory for prestart in MEMORY_PRESTARTS]
    results["memory_rospy_floor_mib"] = round((memory.rospy_floor() or 0) / 2**20, 1)
    for figures in results["memory"]:
        print("memory", json.dumps(figures), flush=True)
    results["original_reference_s"] = {
        "vote_then_leaf": original_reference(False),
        "vote_then_expansion": original_reference(True),
        "measured_by_ROS-ON-DEBIAN_median": 5.59}
    save_results(results)
    return 0

def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    every = sub.add_parser("all")
    every.add_argument("--samples", type=int, default=300)
    every.add_argument("--team", type=int, nargs="*", default=[2, 4, 8])
    every.add_argument("--transitions", type=int, default=30)
    every.add_argument("--observed", type=int, default=10,
                       help="transitions, before the measured ones, during which the probe "
                       "also reads the team topic (message counts, READY stamps)")
    every.add_argument("--prestart", type=int, nargs="*", default=[0, 2],
                       help="pre-started launchers per robot to measure (0 = spawn)")
    every.add_argument("--pause", type=float, default=0.5,
                       help="seconds per robot between transitions, so that each decision "
                       "is measured on a settled team, not under the previous start-up")
    every.add_argument("--idle-seconds", type=float, default=30.0)
    every.add_argument("--scale", type=int, nargs="*", default=[2, 4, 8, 16, 32])
    every.add_argument("--scale-time-scale", type=float, default=20.0)
    every.add_argument("--scale-timeout", type=float, default=1500.0)
    every.add_argument("--scale-runs", type=int, default=3, help="runs of each team size")
    every.add_argument("--memory", type=int, nargs="*", default=[3, 8])
    dec = sub.add_parser("decisions", help="the floor and the team with pre-started "
                         "launchers, latency and CPU per decision; updates the files")
    dec.add_argument("robots", type=int, nargs="*", default=[2, 4, 8])
    dec.add_argument("--prestart", type=int, default=2)
    dec.add_argument("--transitions", type=int, default=30)
    dec.add_argument("--observed", type=int, default=10)
    dec.add_argument("--pause", type=float, default=0.5)
    dec.add_argument("--transport", choices=("topic", "udp"), default="topic",
                     help="the team channel of the team's run; udp also measures the "
                     "floor over datagrams, beside the topic's")
    mem = sub.add_parser("memory", help="the memory scenarios alone; updates the files")
    mem.add_argument("robots", type=int, nargs="*", default=[3, 8])
    mem.add_argument("--prestart", type=int, nargs="+", default=list(MEMORY_PRESTARTS))
    mem.add_argument("--time-scale", type=float, default=5.0)
    mem.add_argument("--timeout", type=float, default=600.0)
    one = sub.add_parser("team", help="one team scenario, printed, no files written")
    one.add_argument("robots", type=int)
    one.add_argument("--prestart", type=int, default=0)
    one.add_argument("--transitions", type=int, default=30)
    one.add_argument("--observed", type=int, default=10,
                       help="transitions, before the measured ones, during which the probe "
                       "also reads the team topic (message counts, READY stamps)")
    one.add_argument("--pause", type=float, default=0.5)
    one.add_argument("--transport", choices=("topic", "udp"), default="topic",
                     help="the team channel")
    one_idle = sub.add_parser("idle", help="the idle scenario alone; updates the files")
    one_idle.add_argument("--seconds", type=float, default=30.0)
    scale = sub.add_parser("scale", help="the sample at these team sizes; updates the files")
    scale.add_argument("robots", type=int, nargs="+")
    scale.add_argument("--time-scale", type=float, default=20.0)
    scale.add_argument("--timeout", type=float, default=1500.0)
    scale.add_argument("--runs", type=int, default=3, help="runs of each team size")
    floor = sub.add_parser("probe-floor")
    floor.add_argument("samples", type=int)
    one_exchange = sub.add_parser("exchange", help="the exchange floor alone, printed")
    one_exchange.add_argument("robots", type=int)
    one_exchange.add_argument("--count", type=int, default=30)
    one_exchange.add_argument("--rounds", action="store_true",
                              help="with the rest of the architecture's messages")
    one_exchange.add_argument("--cheapest", action="store_true",
                              help="READYs to one member, which sends COMMIT to all, and "
                                   "no publisher queues")
    one_exchange.add_argument("--kb-process", action="store_true",
                              help="with --rounds: each knowledge base a process of its "
                                   "own (robot.launch knowledge:=false), not in the peer's")
    one_exchange.add_argument("--transport", choices=("topic", "udp"), default="topic",
                              help="the team's messages on the team topic or as datagrams")
    one_exchange.add_argument("--work", default="",
                              help="what each peer's receiving thread also does with each "
                                   "team message: convert (BITE.py's conversion and "
                                   "checks) or spin:MICROSECONDS of CPU")
    exchange = sub.add_parser("probe-exchange")
    exchange.add_argument("robots", type=int)
    exchange.add_argument("count", type=int)
    exchange.add_argument("--rounds", action="store_true")
    exchange.add_argument("--cheapest", action="store_true")
    exchange.add_argument("--kb-process", action="store_true")
    exchange.add_argument("--work", default="")
    exchange.add_argument("--transport", default="topic")
    team = sub.add_parser("probe-team")
    team.add_argument("robots", type=int)
    team.add_argument("observed", type=int)
    team.add_argument("transitions", type=int)
    few = sub.add_parser("probe-few")
    few.add_argument("robots", type=int)
    few.add_argument("updates", type=int)
    one_few = sub.add_parser("few", help="the few-interested scenario alone; updates the files")
    one_few.add_argument("--robots", type=int, default=8)
    one_few.add_argument("--updates", type=int, default=20)
    one_few.add_argument("--pause", type=float, default=0.3)
    idle = sub.add_parser("probe-idle")
    idle.add_argument("seconds", type=float)
    sub.add_parser("echo")
    sub.add_parser("render", help="rewrite RESULTS.md from results.json")
    args = parser.parse_args()
    if args.command == "all":
        return main_all(args)
    if args.command == "memory":
        return main_memory(args)
    if args.command == "decisions":
        return main_decisions(args)
    if args.command == "team":
        print(json.dumps(run_team(args.robots, args.prestart, args.observed,
                                  args.transitions, args.pause, args.transport),
                         indent=1))
    elif args.command == "idle":
        return main_idle(args)
    elif args.command == "scale":
        return main_scale(args)
    elif args.command == "probe-floor":
        print(json.dumps(probe_floor(args.samples)))
    elif args.command == "exchange":
        scenario = Scenario("<launch/>", free_port())
        time.sleep(2.0)
        print(json.dumps(scenario.probe("probe-exchange", str(args.robots),
                                        str(args.count),
                                        *exchange_flags(args.rounds, args.cheapest,
                                                        args.kb_process, args.work,
                                                        args.transport)),
                         indent=1))
        scenario.close()
    elif args.command == "probe-exchange":
        print(json.dumps(probe_exchange(args.robots, args.count, args.rounds,
                                        args.cheapest, args.kb_process, args.work,
                                        args.transport)))
    elif args.command == "probe-few":
        print(json.dumps(probe_few(args.robots, args.updates)))
    elif args.command == "few":
        return main_few(args)
    elif args.command == "probe-team":
        print(json.dumps(probe_team(args.robots, args.observed, args.transitions)))
    elif args.command == "probe-idle":
        print(json.dumps(probe_idle(args.seconds)))
    elif args.command == "echo":
        return run_echo()
    elif args.command == "render":
        text = render(load_results())
        with open(RESULTS_MD, "w") as handle:
            handle.write(text)
    return 0

if __name__ == "__main__":
    sys.exit(main())
