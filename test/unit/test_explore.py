"""The explorer checks what it says (bite.explore.explorer): on the sample it finds
nothing within a small bound, and a defect planted in the engine is found, with its
property named and the steps that lead to it."""

from bite.engine.rendezvous import Rendezvous
from bite.engine.teaminput import TeamInput
from bite.explore.explorer import Bounds, explore
from bite.explore.world import World
from helpers import sample_plan


def started(robots):
    world = World(sample_plan(), [f"robot{i}" for i in range(1, robots + 1)])
    world.start()
    return world


def test_the_sample_within_a_small_bound_has_no_violation():
    report = explore(started(2), Bounds(depth=4, budget=10.0))
    assert report.violations == []
    assert report.states > 100 and report.line().endswith(": 0 violations")


def test_a_barrier_that_counts_one_ready_too_few_is_found(monkeypatch):
    def one_too_few(self, barrier, now):
        if barrier.outcome is not None:
            return False
        missing = [m for m in barrier.members
                   if m not in barrier.readies and self.awaited(m, barrier, now)]
        return len(missing) <= 1
    monkeypatch.setattr(Rendezvous, "complete", one_too_few)
    report = explore(started(3), Bounds(depth=6, budget=30.0))
    assert [v.prop for v in report.violations] == ["agreement"], report.line()
    assert report.violations[0].trace, "the steps that lead to it"


def test_an_engine_that_raises_on_some_input_is_found(monkeypatch):
    original = TeamInput._on_commit

    def broken(self, msg):
        raise RuntimeError("planted")
    monkeypatch.setattr(TeamInput, "_on_commit", broken)
    report = explore(started(2), Bounds(depth=6, losses=1, budget=30.0))
    assert [v.prop for v in report.violations] == ["no exception"], report.line()
    assert "RuntimeError: planted" in report.violations[0].detail
    assert original is not broken


def test_bite_explore_says_what_it_covered_on_its_last_line(capsys):
    from bite.tools.explore import main
    assert main(["--robots", "2", "--depth", "3", "--budget", "5"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("explored ") and last.endswith(": 0 violations"), last
    assert main(["/no/such/plan.xml"]) == 2
