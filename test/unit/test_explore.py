"""The explorer checks what it says (bite.explore.explorer, bite.explore.properties): on
the sample it finds nothing within a small bound, and each defect planted in the engine
(a copy of one of its functions, changed) is found, with its property named and the
steps that lead to it. A checker that has never failed checks nothing."""

import pytest

from bite.engine.peers import Peers
from bite.engine.planstack import PlanStack
from bite.engine.rendezvous import Rendezvous
from bite.engine.teaminput import TeamInput
from bite.explore.explorer import Bounds, explore
from bite.explore.properties import liveness
from bite.explore.world import World
from bite.plan.model import load_plan
from helpers import sample_plan, write


def started(robots):
    world = World(sample_plan(), [f"robot{i}" for i in range(1, robots + 1)])
    world.start()
    return world


def isolate(world, robot):
    world.cuts |= {(a, b) for other in world.team if other != robot
                   for a, b in ((robot, other), (other, robot))}


def robot3_was_apart():
    """Three robots; robot3 cut off while the others moved on (each part holds the other
    failed), then heard again, and done with move_to_destination too: it enters the
    barrier its teammates decided without it, and the parts must merge."""
    world = started(3)
    world.run(1)
    isolate(world, "robot3")
    world.write("robot1", "AllRobotsReachedDestination")
    world.run(4)
    world.cuts.clear()
    world.write("robot3", "AllRobotsReachedDestination")
    assert world.engines["robot1"].failed == {"robot3"}
    return world


def one_ready_too_few(self, barrier, now):
    """Rendezvous.complete with one READY missing allowed (planted)."""
    if barrier.outcome is not None:
        return False
    missing = [m for m in barrier.members
               if m not in barrier.readies and self.awaited(m, barrier, now)]
    return len(missing) <= 1


def props(report):
    return [v.prop for v in report.violations]


def test_the_sample_within_a_small_bound_has_no_violation():
    report = explore(started(2), Bounds(depth=4, budget=30.0))
    assert report.violations == [], report.violations[0]
    assert report.states > 500 and report.line().endswith(": 0 violations")
    assert report.complete and report.continued > 100, "liveness checked at the bound"


def test_the_sample_on_three_robots_with_a_loss_and_a_death_has_no_violation():
    """Every order to depth 3 (about a minute on two cores), and the fault-free
    continuation to the end of the plan from each state there."""
    report = explore(started(3), Bounds(depth=3, losses=1, kills=1, budget=240.0))
    assert report.violations == [], report.violations[0]
    assert report.states > 1000 and report.continued > 1000, report.covered()


def test_parts_heard_again_heal_into_one_team_in_every_order_to_a_bound():
    report = explore(robot3_was_apart(), Bounds(depth=3, budget=60.0))
    assert report.violations == [], report.violations[0]
    assert report.complete and report.continued > 100


def test_duplicated_messages_change_nothing_to_a_bound():
    report = explore(started(2), Bounds(depth=4, duplicates=1, budget=60.0))
    assert report.violations == [], report.violations[0]
    assert report.states > 1000


def test_a_robot_started_again_rejoins_and_the_team_ends_as_one_in_every_order():
    """robot2 died and was declared; each order in which it starts again and its first
    messages come ends with the team one again (its restart is one of the choices)."""
    world = started(2)
    world.run(1)
    world.kill("robot2")
    world.run(4)
    assert world.engines["robot1"].failed == {"robot2"}
    report = explore(world, Bounds(depth=3, restarts=1, budget=60.0))
    assert report.violations == [], report.violations[0]
    restarted = explore(world, Bounds(depth=1, restarts=1, liveness=False))
    assert restarted.states == explore(world, Bounds(depth=1, liveness=False)).states + 1


def test_a_barrier_that_counts_one_ready_too_few_is_found(monkeypatch):
    monkeypatch.setattr(Rendezvous, "complete", one_ready_too_few)
    report = explore(started(3), Bounds(depth=6, budget=30.0))
    assert props(report) == ["agreement"], report.line()
    assert report.violations[0].trace, "the steps that lead to it"


def test_an_engine_that_raises_on_some_input_is_found(monkeypatch):
    def broken(self, msg):
        raise RuntimeError("planted")
    monkeypatch.setattr(TeamInput, "_on_commit", broken)
    report = explore(started(2), Bounds(depth=6, losses=1, budget=30.0))
    assert props(report) == ["no exception"], report.line()
    assert "RuntimeError: planted" in report.violations[0].detail


def test_a_commit_adopted_by_a_robot_it_leaves_out_is_found(monkeypatch):
    def adopts_any(self, msg):
        # the engine's _on_commit without its tests that the COMMIT's team holds this
        # robot (a robot it leaves out merges instead)
        self._adopt_commit(msg)
    monkeypatch.setattr(TeamInput, "_on_commit", adopts_any)
    report = explore(robot3_was_apart(), Bounds(depth=3, budget=60.0))
    assert props(report) == ["one team"], report.line()
    assert "robot3 ended method_failed" in report.violations[0].detail


def test_a_declaration_that_is_never_withdrawn_is_found(monkeypatch):
    monkeypatch.setattr(Peers, "readmit", lambda self, member, now: None)
    report = explore(robot3_was_apart(), Bounds(depth=1, budget=60.0))
    assert props(report) == ["liveness"], report.line()
    assert "not halted" in report.violations[0].detail


FORK = """
<data>
  <nodes>
    <node nodeName="look"><behaviorName>Look</behaviorName><voteMethod>vote</voteMethod>
      <termCond>Seen</termCond></node>
    <node nodeName="left"><behaviorName>Left</behaviorName><preCond>GoLeft</preCond>
      <termCond>Done</termCond></node>
    <node nodeName="right"><behaviorName>Right</behaviorName><preCond>GoRight</preCond>
      <termCond>Done</termCond></node>
  </nodes>
  <heirarchicalEdges/>
  <sequentialEdges>
    <sequentialEdge from="look" to="left"/>
    <sequentialEdge from="look" to="right"/>
  </sequentialEdges>
</data>
"""


def test_a_vote_that_ignores_the_preconditions_of_its_candidates_is_found(
        monkeypatch, tmp_path):
    """After `look`, only `right`'s precondition holds: a vote over every follower takes
    `left` (the standard vote takes the first it is given)."""
    world = World(load_plan(write(tmp_path, "plan.xml", FORK)), ["robot1", "robot2"])
    world.start()
    world.write("robot2", "GoRight")
    world.run(1)
    assert explore(world, Bounds(depth=3, budget=30.0)).violations == []
    monkeypatch.setattr(PlanStack, "qualifying", lambda self, options, holds: tuple(options))
    report = explore(world, Bounds(depth=3, budget=30.0))
    assert props(report) == ["chosen"], report.line()
    assert "runs left" in report.violations[0].detail


def test_the_fair_continuation_of_a_healthy_start_finishes_the_plan_as_one_team():
    world = started(3)
    assert liveness(world, 60.0) is None
    assert world.halted == {}, "the continuation ran on a copy"


def test_bite_explore_says_what_it_covered_on_its_last_line(capsys):
    from bite.tools.explore import main
    assert main(["--robots", "2", "--depth", "3", "--budget", "5"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("explored ") and last.endswith(": 0 violations"), last
    assert main(["/no/such/plan.xml"]) == 2


@pytest.mark.parametrize("bad", [["--robots", "5"], ["--depth", "0"]])
def test_bite_explore_refuses_bounds_it_cannot_take(bad, capsys):
    from bite.tools.explore import main
    assert main(bad) == 2
    assert "bite_explore:" in capsys.readouterr().out


def test_a_counterexample_is_shortened_written_and_replayed_by_bite_sim(
        monkeypatch, tmp_path, capsys):
    """The planted READY-too-few: bite_explore writes its trace, shortened; bite_sim
    --replay runs it as a story and fails while the defect is there, passes once the
    engine is mended."""
    from bite.tools.explore import main as explore_main
    from bite.tools.sim import main as sim_main
    real = Rendezvous.complete

    monkeypatch.setattr(Rendezvous, "complete", one_ready_too_few)
    trace = str(tmp_path / "found.trace")
    assert explore_main(["--robots", "3", "--depth", "3", "--budget", "20",
                         "--trace", trace]) == 1
    said = capsys.readouterr().out
    assert "VIOLATION agreement:" in said and f"bite_sim --replay {trace}" in said
    text = open(trace).read()
    assert "property agreement" in text and "robots robot1 robot2 robot3" in text
    assert sim_main(["--replay", trace]) == 1
    story = capsys.readouterr().out
    assert "DECISION move_to_destination" in story
    assert story.strip().splitlines()[-1] == f"FAILED: {trace} breaks 'agreement'"
    monkeypatch.setattr(Rendezvous, "complete", real)
    assert sim_main(["--replay", trace]) == 0
    assert "no longer breaks 'agreement'" in capsys.readouterr().out


def test_a_trace_that_does_not_fit_is_refused_naming_its_line(tmp_path, capsys):
    from bite.tools.sim import main as sim_main
    bad = tmp_path / "bad.trace"
    bad.write_text("plan /no/such/plan.xml\nrobots robot1 robot2\n")
    assert sim_main(["--replay", str(bad)]) == 2
    bad.write_text("plan x\nrobots robot1 robot2\nstep deliver\n")
    assert sim_main(["--replay", str(bad)]) == 2
    assert "bad.trace:3: a step is 'step VERB ARG | WORDS'" in capsys.readouterr().out


def test_in_order_each_link_delivers_only_its_first_message():
    from bite.explore.explorer import all_choices
    world = started(3)
    links = {(f.sender, f.receiver) for f in world.flights}
    assert len(world.flights) > len(links), "some link has more than one in flight"
    first = [s for s in all_choices(world, in_order=True) if s[0] == "deliver"]
    anyhow = [s for s in all_choices(world) if s[0] == "deliver"]
    assert len(first) == len(links) < len(anyhow)
    report = explore(world, Bounds(depth=4, in_order=True, budget=60.0))
    assert report.violations == [], report.violations[0]


def test_two_calls_of_one_robot_are_told_apart_in_a_trace():
    """robot1, alone, votes after move_to_destination and again after initialize before
    either vote is answered: a trace names which call each answer is for (shortening
    finds steps by their words; two alike led it to the other call)."""
    from bite.explore.steps import describe
    world = started(2)
    world.run(1)
    world.kill("robot2")
    world.run(4)
    world.finish("robot1")
    world.finish("robot1")
    said = [describe(world, ("answer", str(i))) for i in range(len(world.calls))]
    assert len(said) == 2 and len(set(said)) == 2, said


def test_a_robot_started_again_after_its_teammate_halted_finishes_apart_unblamed():
    """robot2 died and was declared; robot1 finishes the plan alone and halts, and only
    then robot2 starts again: nobody is left to take it back, it finishes the plan by
    itself, and "one team" does not hold robot1's last view (robot2 failed) against
    the team. Once robot1 heard robot2's new start before halting, it would."""
    from bite.explore.fair import continue_fairly
    from bite.explore.steps import take
    world = started(2)
    world.run(1)
    world.kill("robot2")
    world.run(4)
    for step in (("finish", "robot1"), ("finish", "robot1"), ("answer", "1"),
                 ("answer", "1"), ("finish", "robot1"), ("restart", "robot2")):
        take(world, step)
    assert "robot1" in world.halted and world.unheard == {("robot1", "robot2")}
    end = continue_fairly(world, 120.0)
    assert end.world.engines["robot1"].failed == {"robot2"}
    assert all(h.ok for h in end.world.halted.values())
    assert liveness(world, 120.0) is None


def test_a_robot_started_again_is_taken_back_at_the_root_when_the_entry_ended_first():
    """bite_explore --restarts 1's finding (depth 7 from robot2 dead and declared):
    robot1 hears robot2's new start while it runs attack and merges there, but attack
    ends before robot2 could join (it had no stack of robot1's to take), and robot1
    votes at the root, a vote robot2, JOINING, cannot join. It was declared diverged
    after 4 s and the two finished apart; now robot1 takes it back with a merge of the
    root, and the team ends as one."""
    from bite.explore.fair import continue_fairly
    from bite.explore.steps import take
    world = started(2)
    world.run(1)
    world.kill("robot2")
    world.run(4)
    for step in (("finish", "robot1"), ("finish", "robot1"), ("answer", "1"),
                 ("answer", "1"), ("restart", "robot2"), ("deliver", "0"),
                 ("finish", "robot1")):
        take(world, step)
    assert world.engines["robot2"].phase == "JOINING" and not world.unheard
    assert liveness(world, 120.0) is None
    end = continue_fairly(world, 120.0)
    merges = [e.barrier for e in end.world.events(kind="MERGE")]
    assert any(b.startswith("next:root.") for b in merges), merges


def test_a_robot_started_again_before_its_entry_ran_is_taken_back_at_the_root():
    """bite_explore --restarts 1 on three robots, from 50 steps into the fair run (the
    team expanding attack): robot2 dies and starts again, and its teammates merge with it
    at attack, which no heartbeat shows (heartbeats tell the entries that run, and
    attack did not run yet), so robot2 cannot take a stack there. It was declared
    diverged, started the plan at the root alone 10 s later and decided attack's vote
    without the others (agreement broken); now its teammates take it back at the root."""
    from bite.explore.fair import fair_step
    from bite.explore.steps import take
    world = started(3)
    for _count in range(50):
        take(world, fair_step(world))
    for step in (("deliver", "1"), ("tick", "robot1"), ("kill", "robot2"),
                 ("restart", "robot2")):
        take(world, step)
    assert [e.node for e in world.engines["robot1"].stack] == ["attack"]
    assert world.nodes_running("robot1") == []
    assert liveness(world, 120.0) is None
