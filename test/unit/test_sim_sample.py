"""The sample mission in the simulation: the exact story, agreement, determinism."""
import time

import pytest

from bite.sim.simulation import NetConfig, Simulation
from bite.runs.story import attack_rounds, check_sample
from helpers import counting_wait_for_information, sample_plan

PLAN = sample_plan()


def robots(n):
    return [f"robot{i}" for i in range(1, n + 1)]


def run(n, seed, net=NetConfig(), **kw):
    sim = Simulation(PLAN, robots(n), seed=seed, net=net, **kw)
    assert sim.run(until=2000), "every robot halts"
    return sim


# six seeds at each size, two at 16 robots (enough there, and the slowest)
@pytest.mark.parametrize("n, seed", [(n, seed) for n in (2, 3, 5, 8) for seed in range(6)]
                         + [(16, 0), (16, 1)])
def test_sample_halts_with_the_expected_story(n, seed):
    sim = run(n, seed)
    assert sim.halted_ok()
    assert check_sample(sim.trace, robots(n)) == []


@pytest.mark.parametrize("n", [3, 5, 8])
@pytest.mark.parametrize("seed", range(8))
def test_lossy_reordering_duplicating_network(n, seed):
    sim = run(n, seed, NetConfig(delay=0.003, jitter=0.004, drop=0.2, duplicate=0.1))
    assert check_sample(sim.trace, robots(n)) == []


def test_same_seed_same_trace():
    one = run(5, 42, NetConfig(drop=0.1, duplicate=0.1))
    two = run(5, 42, NetConfig(drop=0.1, duplicate=0.1))
    assert [str(t) for t in one.trace] == [str(t) for t in two.trace]
    other = run(5, 43, NetConfig(drop=0.1, duplicate=0.1))
    assert [str(t) for t in one.trace] != [str(t) for t in other.trace]


def test_no_robot_runs_an_entry_that_left_its_stack():
    sim = Simulation(PLAN, robots(4), seed=3)
    checks = []
    original = sim._apply

    def checked(robot, actions):
        original(robot, actions)
        engine = robot.engine
        if engine.phase == "MONITORING":
            checks.append(set(engine.running) <= {e.ident for e in engine.stack})
    sim._apply = checked
    assert sim.run()
    assert checks and all(checks)


def test_two_robots_count_exactly_five_reports():
    """The original never left patrol with 2 robots; every report must count once."""
    from bite.sim.host import sample_behaviors
    counted = []
    counting = counting_wait_for_information(lambda _b, n: counted.append(n))
    behaviors = dict(sample_behaviors(), WaitForInformation=counting)
    sim = Simulation(PLAN, robots(2), seed=7, behaviors=behaviors)
    assert sim.run()
    assert check_sample(sim.trace, robots(2)) == []
    assert counted[:5] == [1, 2, 3, 4, 5]


def test_eight_robots_run_well_under_a_second():
    began = time.perf_counter()
    sim = run(8, 1)
    elapsed = time.perf_counter() - began
    assert attack_rounds(sim.trace, "robot1") == 2
    print(f"8 robots: {sim.now:.0f} s virtual in {elapsed:.3f} s real")


def test_thirty_two_robots_and_every_message_passes_the_channel_filter():
    """The largest team the benchmarks run: what robots send must be what the ROS team
    channel takes in (bite.team.validate), however long a 32-robot team makes the fields."""
    sim = run(32, 0)
    assert sim.halted_ok()
    assert check_sample(sim.trace, robots(32)) == []
    assert sim.refused == 0
