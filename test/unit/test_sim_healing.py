"""A team that heals, in the simulation: partitions both ways and one way, pauses and
restarts, at random moments; once the last has ended the team finishes the plan as one
team."""
import pytest

from bite.team import causes
from bite.sim.faults import Fault, draw, healed_problems
from bite.sim.simulation import NetConfig, Simulation
from helpers import sample_plan
from sweeps import seed_parts

PLAN = sample_plan()
SEEDS = 200
QUICK = 25      # of them in every make test; the rest in make test-long
NET = NetConfig(delay=0.003, jitter=0.004, drop=0.05, duplicate=0.05)


def robots(n):
    return [f"robot{i}" for i in range(1, n + 1)]


def run(seed, n, faults):
    sim = Simulation(PLAN, robots(n), seed=seed, net=NET)
    for fault in faults:
        fault.apply(sim)
    sim.run(until=3000)
    return sim




@pytest.mark.parametrize("seeds", seed_parts(SEEDS, QUICK))
@pytest.mark.parametrize("n", [3, 5, 8])
def test_partitions_and_pauses_heal_into_one_team_200_seeds(n, seeds):
    bad = []
    for seed in seeds:
        faults = draw(seed, robots(n))
        problems = healed_problems(run(seed, n, faults), faults)
        if problems:     # replay: bite_sim --robots n --seed s --faults-seed s --drop ..
            bad.append((seed, [str(f) for f in faults], problems[:2]))
    assert bad == []


def test_a_merge_waits_for_the_robot_that_still_holds_this_one_failed():
    """8 robots, seed 47: robot4, robot5 and robot8 cut off both ways 22.6-27.7 s, then
    robot1 restarted 31.5-39.7 s. At the heal robot1's READY at the root merge still
    leaves robot8 out (it readmits robot8 a few ms later). robot8 decided there without
    robot1 while robot1 and the others counted both: their entries differed, and a later
    root vote was decided with different teams. A merge now waits, for one failure
    timeout, for a READY that names this robot from a member it holds live, and one
    readmitted while it waits at a merge takes part in it (bite.engine.relay's copies
    completed it before that member's READY came)."""
    faults = draw(47, robots(8))
    sim = run(47, 8, faults)
    assert healed_problems(sim, faults) == []
    teams = {}
    for line in sim.lines(kind="DECISION"):
        if line.barrier.startswith("next:root."):
            teams.setdefault(line.barrier, set()).add(line.team)
    assert teams, "the parts merged at the root"
    assert all(found == {tuple(robots(8))} for found in teams.values()), \
        f"every robot decided each root merge with all eight: {teams}"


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
    assert sim.lines("robot1", "HALT")[0].cause == causes.PLAN_FINISHED


def test_a_two_way_split_runs_in_two_parts_then_merges():
    split = Fault("two-way", ("robot1",), 30.0, 38.0)
    sim = run(1, 5, [split])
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
    assert first.barrier.startswith("expand:") and "root" not in first.barrier
    starts = [t.node for t in back if t.kind == "START"][:3]
    assert starts == ["initialize", "patrol", "search_enemy"], "it took the team's stack"
    for robot in ("robot1", "robot3"):
        [told] = sim.lines(robot, "READMIT")
        assert told.team == ("robot2",)


def test_a_robot_restarted_as_the_team_finishes_hears_that_it_finished():
    """robot2's node dies just before the end and respawns just after it: its
    teammates, halted, still answer (they linger while a failed member may come back),
    and it finishes too instead of starting the plan alone (the sample's
    wait_for_information would wait for ever)."""
    end = min(t.time for t in run(1, 3, []).lines(kind="HALT"))
    restart = Fault("restart", ("robot2",), end - 1.3, end + 1.7)
    sim = run(1, 3, [restart])
    assert healed_problems(sim, [restart]) == []
    ends = {t.robot: t.time for t in sim.lines(kind="HALT")}
    assert ends["robot1"] < end + 1.7 and ends["robot3"] < end + 1.7, \
        "the others finished first"
    back = [t for t in sim.trace if t.robot == "robot2" and t.time >= end + 1.7]
    assert [t.kind for t in back][:3] == ["RESTARTED", "MERGE", "HALT"]
    assert back[2].cause == causes.PLAN_FINISHED
    assert not [t for t in back if t.kind == "START"], "it started nothing alone"


@pytest.mark.parametrize("at", [20.0, 30.0, 45.0])
def test_a_restarted_knowledge_base_is_caught_up_and_the_story_holds(at):
    """robot1's knowledge base dies and respawns mid-mission, knowing nothing and
    numbering its messages from 1 again. Its teammates see its new incarnation, forget
    what they received from it and catch it up; it asks for what it lacks. The sample's
    story holds (wait_for_information counts five reports per round, none twice), and it
    believes what its teammates believe."""
    from bite.runs.story import check_sample
    from bite.sim.host import sample_behaviors
    from helpers import counting_wait_for_information
    counts = []
    behaviors = dict(sample_behaviors(), WaitForInformation=counting_wait_for_information(
        lambda instance, reports: counts.append((instance, reports))))
    sim = Simulation(PLAN, robots(3), seed=1, net=NET, behaviors=behaviors)
    sim.restart_kb("robot1", at)
    assert sim.run(until=3000) and sim.halted_ok()
    assert [t.time for t in sim.trace if t.kind == "KB_RESTARTED"] == [at]
    assert check_sample(sim.trace, robots(3)) == []
    for behavior in {b for b, _ in counts}:
        seen = [n for b, n in counts if b == behavior]
        assert seen == sorted(set(seen)), "no report counted twice"
    beliefs = [r.kb.store.snapshot() for r in sim.robots.values()]
    assert beliefs[0] == beliefs[1] == beliefs[2]


def test_knowledge_made_apart_reaches_the_team_once_and_beliefs_converge():
    """Facts made while the team was split reach, after the heal, the robots whose
    behaviours need them: no behaviour counts a report twice, and every robot ends
    believing the same value of every key (the FUSE policy applied to the same
    versions), for 40 seeds of a split of the robot that waits for information from its
    searchers, at a random moment of the patrol."""
    import random
    from bite.sim.host import sample_behaviors
    from helpers import counting_wait_for_information
    bad, merged = [], 0
    for seed in range(40):
        counts = []
        behaviors = dict(sample_behaviors(), WaitForInformation=counting_wait_for_information(
            lambda instance, reports: counts.append((instance, reports))))
        start = random.Random(seed).uniform(14.0, 30.0)
        split = Fault("two-way", ("robot1",), start, start + random.Random(-seed).uniform(
            3.0, 8.0))
        sim = Simulation(PLAN, robots(3), seed=seed, net=NET, behaviors=behaviors)
        split.apply(sim)
        sim.run(until=3000)
        problems = healed_problems(sim, [split])
        for behavior in {b for b, _ in counts}:
            seen = [n for b, n in counts if b == behavior]
            if seen != sorted(set(seen)):
                problems.append(f"a report counted twice: {seen}")
        beliefs = [r.kb.store.snapshot() for r in sim.robots.values()]
        if any(b != beliefs[0] for b in beliefs):
            problems.append(f"beliefs differ: {beliefs}")
        if problems:
            bad.append((seed, str(split), problems[:2]))
        merged += bool(sim.lines(kind="MERGE"))
    assert bad == []
    assert merged >= 30, f"the splits did split the team (merged in {merged} of 40)"
