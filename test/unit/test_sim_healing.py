"""A team that heals, in the simulation: partitions both ways and one way, pauses and
restarts, at random moments; once the last has ended the team finishes the plan as one
team."""
import pytest

from bite.faults import Fault, draw, healed_problems
from bite.sim import NetConfig, Simulation
from helpers import sample_plan

PLAN = sample_plan()
SEEDS = 200
NET = NetConfig(delay=0.003, jitter=0.004, drop=0.05, duplicate=0.05)


def robots(n):
    return [f"robot{i}" for i in range(1, n + 1)]


def run(seed, n, faults):
    sim = Simulation(PLAN, robots(n), seed=seed, net=NET)
    for fault in faults:
        fault.apply(sim)
    sim.run(until=3000)
    return sim


@pytest.mark.parametrize("n", [3])
def test_partitions_and_pauses_heal_into_one_team_200_seeds(n):
    bad = []
    for seed in range(SEEDS):
        faults = draw(seed, robots(n))
        problems = healed_problems(run(seed, n, faults), faults)
        if problems:     # replay: bite_sim --robots n --seed s --faults-seed s --drop ..
            bad.append((seed, [str(f) for f in faults], problems[:2]))
    assert bad == []


def test_a_paused_robot_is_readmitted_and_rejoins_where_the_team_repaired():
    """robot1 waits for information alone; frozen for 6 s, it is declared failed, and
    a searcher takes over. Heard again, it is readmitted and the patrol is allocated
    again with all three, not halted as before."""
    pause = Fault("pause", ("robot1",), 20.0, 26.0)
    sim = run(1, 3, [pause])
    assert healed_problems(sim, [pause]) == []
    for robot in ("robot2", "robot3"):
        assert [t.team for t in sim.lines(robot, "FAILURE")] == [("robot1",)]
        [readmit] = sim.lines(robot, "READMIT")
        assert readmit.team == ("robot1",) and 26.0 <= readmit.time < 27.0
    merges = sim.lines(kind="MERGE")
    assert {t.robot for t in merges} == {"robot1", "robot2", "robot3"}
    assert {t.node for t in merges} == {"patrol"}
    assert all(t.team == ("robot1", "robot2", "robot3") for t in merges)
    assert sim.lines("robot1", "FAILURE") == [], "its own pause is not the others' silence"
    assert sim.lines("robot1", "HALT")[0].detail == "plan finished"


def test_a_two_way_split_runs_in_two_parts_then_merges():
    split = Fault("two-way", ("robot1",), 30.0, 38.0)
    sim = run(2, 5, [split])
    assert healed_problems(sim, [split]) == []
    apart = [t for t in sim.lines(kind="DECISION") if 32.0 < t.time < 38.0]
    assert any(t.team == ("robot1",) for t in apart), "robot1 went on alone meanwhile"
    assert sim.lines(kind="MERGE"), "the parts merged"
    assert sum(r.engine.readmitted for r in sim.robots.values()) >= 5


def test_a_restarted_robot_rejoins_where_the_team_is_not_at_the_root():
    restart = Fault("restart", ("robot2",), 20.0, 21.0)
    sim = run(1, 3, [restart])
    assert healed_problems(sim, [restart]) == []
    back = [t for t in sim.trace if t.robot == "robot2" and t.time >= 21.0]
    assert back[0].kind == "RESTARTED"
    [first] = [t for t in back if t.kind == "DECISION"][:1]
    assert first.node == "search_enemy", "it is allocated a child of patrol, as the team"
    assert "root" not in first.detail and first.detail.startswith("expand:")
    starts = [t.node for t in back if t.kind == "START"][:3]
    assert starts == ["initialize", "patrol", "search_enemy"], "it took the team's stack"
    for robot in ("robot1", "robot3"):
        [told] = sim.lines(robot, "READMIT")
        assert told.team == ("robot2",)
