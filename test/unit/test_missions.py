"""Generated missions in the simulation against the reference interpreter.

Any mission, not only the sample: 500 generated plans with their own allocation and vote
strategies (per-robot params, uneven splits, singletons, everyone together, votes with
params), each on three networks. A failure names the mission seed, the network and the
network seed; `bite_sim --mission-seed N --net K --seed S` replays it.
"""
import pytest

from bite.missions.generate import generate, generate_inconsistent
from bite.missions.simulate import NETWORKS, differences, disagreement_problems, simulate
from bite.missions.reference import run_reference
from bite.missions.strategies import Allocation, Traitor
from sweeps import chunk_starts

MISSIONS = 500
INCONSISTENT = 100
CHUNK = 50
QUICK = 100       # missions in every make test; the rest in make test-long


@pytest.mark.parametrize("net", range(len(NETWORKS)))
@pytest.mark.parametrize("first", chunk_starts(MISSIONS, CHUNK, QUICK))
def test_every_robot_runs_what_the_reference_runs(first, net):
    bad = []
    for seed in range(first, first + CHUNK):
        problems = differences(generate(seed), seed, NETWORKS[net])
        if problems:
            bad.append(f"bite_sim --mission-seed {seed} --net {net} --seed {seed}: "
                       f"{problems[:3]}")
    assert bad == []


@pytest.mark.parametrize("net", range(len(NETWORKS)))
@pytest.mark.parametrize("first", chunk_starts(INCONSISTENT, CHUNK, QUICK // 2))
def test_inconsistent_methods_are_named_by_both_sides_and_nobody_fails(first, net):
    bad = []
    for seed in range(first, first + CHUNK):
        mission, _method, traitor = generate_inconsistent(seed)
        problems = disagreement_problems(simulate(mission, seed, NETWORKS[net]), traitor)
        if problems:
            bad.append(f"bite_sim --mission-seed {seed} --inconsistent --net {net} "
                       f"--seed {seed}: {problems[:3]}")
    assert bad == []


def test_the_generator_covers_the_shapes_users_write():
    """Over the property tests' seeds: every depth, fan-out and follower count the issue
    names, and every kind of strategy and params, are exercised (not only the sample's)."""
    depths, fanouts, followers, kinds, modes, votes_with_params = set(), set(), set(), \
        set(), set(), False
    for seed in range(MISSIONS):
        mission = generate(seed)
        nodes = mission.by_name()

        def depth(name, level=1):
            return max([level] + [depth(c, level + 1) for c in nodes[name].children] +
                       [depth(f, level) for f in nodes[name].followers])
        depths.add(depth(mission.nodes[0].name))
        fanouts |= {len(n.children) for n in mission.nodes if n.children}
        followers |= {len(n.followers) for n in mission.nodes}
        for _name, strategy in mission.methods:
            if isinstance(strategy, Allocation):
                kinds.add(strategy.kind)
                modes.add(strategy.params)
            elif strategy.params != "none":
                votes_with_params = True
    assert depths == {1, 2, 3, 4}
    assert fanouts == {1, 2, 3, 4}
    assert followers == {0, 1, 2, 3}
    assert kinds == {"together", "split", "singletons", "last_alone"}
    assert modes == {"none", "shared", "per_robot", "list"}
    assert votes_with_params


def test_the_same_seed_gives_the_same_mission_and_the_same_run():
    assert generate(17) == generate(17) and generate(17) != generate(18)
    one, two = (simulate(generate(17), 3, NETWORKS[1]) for _ in range(2))
    assert [str(t) for t in one.sim.trace] == [str(t) for t in two.sim.trace]


def test_an_inconsistent_mission_has_a_traitor_among_those_its_method_serves():
    for seed in range(20):
        mission, method, traitor = generate_inconsistent(seed)
        assert isinstance(mission.method(method), Traitor)
        served = [team for name, _nodes, team in run_reference(mission).calls
                  if name == method]
        assert any(traitor in team and len(team) > 1 for team in served)
