"""A team that survives, in the simulation: loss, duplication, reordering, dead robots."""
import random

import pytest

from bite.team import causes
from bite.engine import EngineConfig
from bite.sim.faults import Fault, healed_problems
from bite.sim.simulation import NetConfig, Simulation
from bite.runs.story import attack_rounds, check_agreement, check_sample
from helpers import sample_plan
from sweeps import seed_parts

PLAN = sample_plan()
SEEDS = 200
QUICK = 25      # of them in every make test; the rest in make test-long
LOSSY = NetConfig(delay=0.003, jitter=0.004, drop=0.2, duplicate=0.1)


def robots(n):
    return [f"robot{i}" for i in range(1, n + 1)]


@pytest.mark.parametrize("seeds", seed_parts(SEEDS, QUICK))
@pytest.mark.parametrize("n", [3, 5, 8])
def test_lossy_network_200_seeds(n, seeds):
    bad = []
    for seed in seeds:
        sim = Simulation(PLAN, robots(n), seed=seed, net=LOSSY)
        finished = sim.run(until=3000)
        problems = check_sample(sim.trace, robots(n)) if finished else ["no halt"]
        if problems and finished and sim.lines(kind="FAILURE"):
            problems = healed_from_loss(sim)
        if problems:
            bad.append((seed, problems[:2]))
    assert bad == []


def healed_from_loss(sim):
    """What is wrong with a run in which loss alone silenced a robot for a failure
    timeout (ten heartbeats in a row lost to one teammate: about one run in 200 here),
    so that it was declared failed and readmitted, and the team merged again, re-running
    the level it was at: the team must have healed (every robot halted ok, the last
    decisions one team's, the barriers agreeing after it) and each robot attacked twice."""
    healed = max(t.time for t in sim.trace if t.kind in ("READMIT", "MERGE"))
    problems = healed_problems(sim, [Fault("loss", (), 0.0, healed)])
    problems += [f"{robot}: {attack_rounds(sim.trace, robot)} attack rounds"
                 for robot in sim.robots if attack_rounds(sim.trace, robot) != 2]
    return problems


@pytest.mark.parametrize("seeds", seed_parts(SEEDS, QUICK))
@pytest.mark.parametrize("n", [3, 5, 8])
def test_any_robot_killed_at_any_time_200_seeds(n, seeds):
    timeout = EngineConfig().failure_timeout
    bad = []
    for seed in seeds:
        pick = random.Random(seed)
        victim, when = pick.choice(robots(n)), pick.uniform(0.0, 80.0)
        sim = Simulation(PLAN, robots(n), seed=seed, net=LOSSY)
        sim.kill(victim, when)
        finished = sim.run(until=3000)
        problems = [] if finished and sim.halted_ok() else ["survivors did not halt"]
        killed = any(t.kind == "KILLED" for t in sim.trace)
        for robot in sim.survivors():
            if attack_rounds(sim.trace, robot) != 2:
                problems.append(f"{robot}: {attack_rounds(sim.trace, robot)} attack rounds")
            noticed = [t.time for t in sim.lines(robot, "FAILURE") if victim in t.team]
            halted = sim.lines(robot, "HALT")
            if killed and halted and halted[0].time > when + timeout + 0.5:
                if not noticed or noticed[0] - when > timeout + 0.5:
                    problems.append(f"{robot} noticed the failure late: {noticed}")
        # the dead robot may have decided alone just before dying; survivors must agree
        problems += check_agreement([t for t in sim.trace if t.robot != victim])
        if problems:
            bad.append((seed, victim, round(when, 1), problems[:2]))
    assert bad == []


def test_the_lonely_waiter_dies_and_a_searcher_takes_over():
    sim = Simulation(PLAN, robots(3), seed=1)
    sim.kill("robot1", 20.0)
    assert sim.run() and sim.halted_ok()
    takeover = [t for t in sim.lines("robot2", "DECISION")
                if t.node == "wait_for_information" and t.time > 20.0]
    assert takeover and takeover[0].team == ("robot2",)
    assert takeover[0].barrier.startswith("expand:")
    for robot in ("robot2", "robot3"):
        assert attack_rounds(sim.trace, robot) == 2


def one_way_cut(seed, sender, receiver, start):
    """The sample mission where `receiver` hears nothing from `sender` for three failure
    timeouts from `start` (an overloaded robot, a flaky radio), all else intact."""
    timeout = EngineConfig().failure_timeout
    sim = Simulation(PLAN, robots(3), seed=seed)
    sim.cut(sender, receiver, start, start + 3 * timeout)
    return sim, sim.run(until=3000)


def test_a_one_way_cut_is_declared_then_healed_into_one_team():
    # robot1 and robot3 stop hearing robot2 for 6 s (robot2 hears them): nobody vouches
    # for it, so robot1 takes robot2 for failed and decides without it; once it hears
    # robot2 again (and robot2 hears it), it readmits it and the three finish the plan
    # as one team
    timeout = EngineConfig().failure_timeout
    sim = Simulation(PLAN, robots(3), seed=0)
    for receiver in ("robot1", "robot3"):
        sim.cut("robot2", receiver, 20.0, 20.0 + 3 * timeout)
    assert sim.run(until=3000) and sim.halted_ok()
    first = sim.lines("robot1", "FAILURE")[0]
    assert (first.cause, first.team) == (causes.ROBOT_SILENT, ("robot2",))
    readmits = [t for t in sim.lines("robot1", "READMIT") if t.team == ("robot2",)]
    assert readmits and readmits[0].time >= 26.0
    assert {name: robot.engine.failed for name, robot in sim.robots.items()} == \
        {"robot1": set(), "robot2": set(), "robot3": set()}
    cut = Fault("one-way", ("robot2",), 20.0, 26.0)
    assert healed_problems(sim, [cut]) == []


def test_a_robot_one_teammate_cannot_hear_but_another_can_is_not_declared():
    # robot1 alone stops hearing robot2 for 6 s; robot3 hears robot2 and says so in its
    # heartbeats (it vouches for it): robot2 is not declared failed, robot1 learns the
    # team's decisions from robot3's COMMITs meanwhile, and the team never splits
    sim, finished = one_way_cut(0, "robot2", "robot1", 20.0)
    assert finished and sim.halted_ok()
    assert sim.lines(kind="FAILURE") == [] and sim.lines(kind="MERGE") == []
    assert check_sample(sim.trace, robots(3)) == []


@pytest.mark.parametrize("sender,receiver", [("robot2", "robot1"), ("robot1", "robot2"),
                                             ("robot3", "robot2")])
def test_after_a_one_way_cut_nobody_waits_at_a_barrier_forever(sender, receiver):
    """Before divergence was detected, a robot declared failed by one teammate only was
    waited for by the others at barriers its declarer never reached: the team hung."""
    stuck = []
    for seed in range(12):
        for start in (5.0, 20.0, 40.0, 60.0):
            sim, finished = one_way_cut(seed, sender, receiver, start)
            waiting = {name: robot.engine.waiting_for()
                       for name, robot in sim.robots.items()
                       if robot.halted is None and robot.engine.barrier is not None}
            if waiting:
                stuck.append((seed, start, waiting))
            elif not finished:
                # the plan itself may need teammates a split took away: never a barrier
                assert all(r.engine.phase == "MONITORING" for r in sim.robots.values()
                           if r.halted is None)
    assert stuck == []
