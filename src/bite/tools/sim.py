"""`bite_sim`: the sample mission on N simulated robots, with a faulty network.

Prints each robot's trace and a one-line summary; exits 0 only when every robot halted
after the sample's story (two attack rounds, each robot in its expected roles).
With `--mission-seed N` it replays generated mission N (bite.missions.generate) instead, on one
of the property tests' networks (`--net`), and exits 0 only when every robot's run
equals the reference interpreter's; `--inconsistent` makes one of its methods disagree,
and then exits 0 only when the disagreement is reported by both sides and nobody fails.
With `--faults-seed N` the sample meets the partitions and pauses the healing tests draw
for seed N (bite.sim.faults), and exits 0 only when the team finished it as one team.
With `--package-dir DIR` it runs another package's plan.xml with the behaviours its
src/BehaviorLauncher.py registers (or `--launcher FILE`'s), and exits 0 when every robot
halted ok: the sample's story is checked only for bite's own sample.
With `--replay TRACE` it runs a counterexample `bite_explore --trace` wrote, step by step,
and exits 1 while it still breaks its property (bite.tools.replay).
"""
from __future__ import annotations

import argparse
import os
import time
from typing import List, Optional, Tuple

from bite.team import causes
from bite.team.eventkinds import DECISION
from bite.sim.faults import Fault, draw, healed_problems
from bite.missions.generate import generate, generate_inconsistent
from bite.missions.simulate import NETWORKS, differences, disagreement_problems, simulate
from bite.tools.ownfiles import NotInstalled, package_dir, program
from bite.plan.model import PlanError, load_plan, package_plan_paths
from bite.sim.master import MasterLink
from bite.sim.simulation import NetConfig, Simulation
from bite.sim.host import BehaviorClasses
from bite.sim.links import LINUX_RTO_MAX
from bite.runs.story import attack_rounds, check_sample
from bite.tools.replay import run_trace


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bite_sim", description=__doc__.split("\n")[0])
    parser.add_argument("--robots", type=int, default=3, help="team size (>= 2)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--drop", type=float, default=0.0, help="loss probability per copy")
    parser.add_argument("--delay", type=float, default=2.0, help="mean one-way delay, ms")
    parser.add_argument("--duplicate", type=float, default=0.0,
                        help="duplication probability per copy")
    parser.add_argument("--kill", action="append", default=[], metavar="ROBOT@SECONDS",
                        help="kill a robot at a virtual time (repeatable)")
    parser.add_argument("--package-dir", default=None,
                        help="package whose plan.xml/dependencies.xml to run (default: "
                             "bite's sample)")
    parser.add_argument("--launcher", default=None, metavar="FILE",
                        help="the BehaviorLauncher.py whose BEHAVIORS run (default: the "
                             "package directory's src/BehaviorLauncher.py)")
    parser.add_argument("--quiet", action="store_true", help="summary line only")
    parser.add_argument("--mission-seed", type=int, default=None, metavar="N",
                        help="replay generated mission N against the reference instead")
    parser.add_argument("--net", type=int, default=0, choices=range(len(NETWORKS)),
                        help="with --mission-seed: which test network (0 clean, 1 lossy, "
                             "2 slow); its seed is --seed")
    parser.add_argument("--inconsistent", action="store_true",
                        help="with --mission-seed: make one method disagree")
    parser.add_argument("--tcp-loss", type=float, default=0.0, metavar="P",
                        help="the first half of the robots and the rest are two hosts "
                             "whose link loses P of its packets, under TCP (stalls, "
                             "in order), as test_netns's lossy run")
    parser.add_argument("--udp-loss", type=float, default=0.0, metavar="P",
                        help="the first half of the robots and the rest are two hosts "
                             "whose link loses P of the datagrams crossing it, each way, "
                             "as the udp team channel across test_netns's lossy link")
    parser.add_argument("--tcp-rto-max", type=float, default=NetConfig.rto_max,
                        metavar="S", help="with --tcp-loss: the most a retransmission "
                        "waits (1 s, as bite sets the team topic's sockets on Linux 6.15 "
                        f"and later; {LINUX_RTO_MAX:g} on older kernels)")
    parser.add_argument("--tcp-linear-retries", type=int,
                        default=NetConfig.linear_retries, metavar="N",
                        help="with --tcp-loss: retransmissions that wait the least "
                        "timeout before it doubles (6, thin-stream linear timeouts; 0 "
                        "is Linux's default, as rospy leaves it)")
    parser.add_argument("--one-master", action="store_true",
                        help="with --udp-loss or --tcp-loss: one ROS master, on the first "
                        "host, which the second host's robots call across the lossy link "
                        "(they start late, and so does each of their behaviours; "
                        "bite.sim.master), as test_netns with one master")
    parser.add_argument("--replay", default="", metavar="TRACE",
                        help="run a counterexample bite_explore wrote (--trace) again and "
                             "print it as a story")
    parser.add_argument("--faults-seed", type=int, default=None, metavar="N",
                        help="partitions and pauses drawn for seed N, as the healing "
                             "tests do (the team must finish as one team)")
    return parser


def replay(args: argparse.Namespace) -> int:
    """One generated mission, as the property tests run it."""
    if args.inconsistent:
        mission, method, traitor = generate_inconsistent(args.mission_seed)
    else:
        mission, method, traitor = generate(args.mission_seed), "", ""
    print(mission.describe())
    if traitor:
        print(f"inconsistent: {traitor} answers {method} differently")
    got = simulate(mission, args.seed, NETWORKS[args.net])
    if not args.quiet:
        for line in got.sim.trace:
            print(line)
    problems = disagreement_problems(got, traitor) if traitor else \
        differences(mission, args.seed, NETWORKS[args.net])
    for problem in problems:
        print("PROBLEM:", problem)
    print(f"{'OK' if not problems else 'FAILED'}: mission seed {args.mission_seed}, "
          f"net {args.net}, seed {args.seed}, {len(mission.robots)} robots, "
          f"{len(mission.nodes)} plan nodes, {got.sim.now:.1f} s virtual")
    return 0 if not problems else 1


def _problems(args: argparse.Namespace, sim: Simulation, faults: List[Fault],
              sample: bool, robots: List[str], survivors: List[str]) -> List[str]:
    """What is wrong with the run, by what it was: the healing faults' checks, the
    plan finished across a lossy link, another package's mission (halting ok is the
    check), the sample with kills (two attack rounds each), or the sample's story."""
    if faults:
        return healed_problems(sim, faults)
    if args.tcp_loss or args.udp_loss:
        # merges on the way change the sample's story: finishing the plan is the check
        return [f"{r}: {robot.halted.reason if robot.halted else 'did not halt'}"
                for r, robot in sim.robots.items()
                if robot.halted is None or robot.halted.cause != causes.PLAN_FINISHED]
    if not sample:
        return []
    if args.kill:
        return [f"{r}: {attack_rounds(sim.trace, r)} attack rounds, expected 2"
                for r in survivors if attack_rounds(sim.trace, r) != 2]
    return check_sample(sim.trace, robots)


def _launcher(args: argparse.Namespace) -> Tuple[str, bool]:
    """The BehaviorLauncher.py whose BEHAVIORS run, and whether it is bite's own (the
    sample's: its story is checked at the end)."""
    own = program("BehaviorLauncher.py")
    launcher = args.launcher or (os.path.join(args.package_dir, "src", "BehaviorLauncher.py")
                                 if args.package_dir else own)
    return launcher, os.path.realpath(launcher) == os.path.realpath(own)


def _wrong_arguments(args: argparse.Namespace) -> str:
    """What is wrong with a run's arguments ('' when nothing)."""
    if args.robots < 2:
        return "the sample mission needs at least 2 robots (--robots 2 or more)"
    if args.one_master and not (args.udp_loss or args.tcp_loss):
        return "--one-master needs a lossy link between the hosts (--udp-loss P or " \
            "--tcp-loss P)"
    return ""


def _master(args: argparse.Namespace, robots: List[str]) -> Optional[MasterLink]:
    """With --one-master: the master on the first host, across the lossy link from the
    second (a packet's loss each way: --tcp-loss is a try's, a segment's or its ACK's)."""
    if not args.one_master:
        return None
    each_way = args.udp_loss or 1 - (1 - args.tcp_loss) ** 0.5
    return MasterLink(frozenset(robots[len(robots) // 2:]), each_way,
                      rto_max=args.tcp_rto_max)


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    if args.replay or args.mission_seed is not None:
        return run_trace(args.replay) if args.replay else replay(args)
    if (wrong := _wrong_arguments(args)):
        print(f"bite_sim: {wrong}")
        return 2
    try:
        launcher, sample = _launcher(args)
        plan = load_plan(*package_plan_paths(args.package_dir or package_dir()))
    except NotInstalled as error:
        print(f"bite_sim: {error}")
        return 2
    except PlanError as error:
        print(error)
        return 1
    robots = [f"robot{i}" for i in range(1, args.robots + 1)]
    net = NetConfig(delay=args.delay / 1000.0, jitter=args.delay / 1000.0,
                    drop=args.drop, duplicate=args.duplicate,
                    linear_retries=args.tcp_linear_retries, rto_max=args.tcp_rto_max)
    try:
        behaviors = BehaviorClasses(launcher)
    except (OSError, ValueError, SyntaxError) as error:
        print(f"bite_sim: {error}")
        return 2
    sim = Simulation(plan, robots, args.seed, net, behaviors=behaviors,
                     master=_master(args, robots))
    for item in args.kill:
        name, _, when = item.partition("@")
        if name not in sim.robots:
            print(f"bite_sim: --kill {item}: no robot '{name}' (robots are {robots})")
            return 2
        sim.kill(name, float(when or 0))
    faults = draw(args.faults_seed, robots) if args.faults_seed is not None else []
    for fault in faults:
        print("fault:", fault)
        fault.apply(sim)
    for kind, loss in (("lossy", args.tcp_loss), ("dropping", args.udp_loss)):
        if loss:   # two hosts: the first half of the robots and the rest
            link = Fault(kind, tuple(robots[:len(robots) // 2]), 0.0, 3600.0, loss)
            print("fault:", link)
            link.apply(sim)
    began = time.perf_counter()
    finished = sim.run()
    wall = time.perf_counter() - began
    if not args.quiet:
        for robot in robots:
            print(f"--- {robot}")
            for line in sim.lines(robot):
                print(line)
    survivors = sim.survivors()
    problems = _problems(args, sim, faults, sample, robots, survivors)
    if not finished or not sim.halted_ok():
        problems.insert(0, "not every robot halted")
    for problem in problems:
        print("PROBLEM:", problem)
    print(f"{'OK' if not problems else 'FAILED'}: {len(robots)} robots, seed {args.seed}, "
          f"{len(survivors)} survived, {sim.now:.1f} s virtual in {wall:.3f} s real, "
          f"{sim.messages} team messages, {len(sim.lines(kind=DECISION))} decisions")
    return 0 if not problems else 1
