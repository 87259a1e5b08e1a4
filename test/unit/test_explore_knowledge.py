"""The knowledge properties the explorer checks with each robot's real knowledge base
running (World(knowledge=True), bite.explore.knowing): on the sample nothing is found
within a small bound, lost and duplicated messages included, and a knowledge base with a
defect planted (one that ignores NACKs, one that hands on what it receives without
asking whether it had it) is found, with its property named."""

from bite.explore.explorer import Bounds, explore
from bite.explore.fair import continue_fairly, fair_step, settle_knowledge
from bite.explore.properties import reached
from bite.explore.steps import take
from bite.explore.steps import describe
from bite.explore.trace import Trace, parse, shorten
from bite.explore.world import World
from bite.knowledge.base import KnowledgeBase
from bite.team.messages import FACT
from bite.tools.explore import main as explore_main
from helpers import SAMPLE_PLAN, sample_plan


def knowing(robots):
    world = World(sample_plan(), [f"robot{i}" for i in range(1, robots + 1)],
                  knowledge=True)
    world.start()
    return world


def telling(robots):
    """The fair run of the sample up to the first fact in flight that is not a
    condition (ReachedDestination, which Initialize's teammates depend on): what the
    knowledge base's own numbering, NACKs and digests must carry, as no barrier does.
    With the steps that led there, each with its words."""
    world, taken = knowing(robots), []
    conditions = world.plan.condition_keys()
    while not any(f.msg.kind == FACT and any(x.key not in conditions for x in f.msg.facts)
                  for f in world.flights):
        step = fair_step(world)
        assert step is not None, "the run ended before any behaviour told anything"
        taken.append((step, describe(world, step)))
        take(world, step)
    world.taken = tuple(taken)
    return world


def test_the_fair_run_brings_every_version_to_whom_it_is_owed():
    end = continue_fairly(knowing(3), 120.0)
    assert not end.stuck and end.broken is None
    settle_knowledge(end.world)
    assert reached(end.world) is None
    kinds = {f.key for f in end.world.facts}
    assert "ReachedDestination" in kinds and "AllRobotsReachedDestination" in kinds
    owed = {robot: k.owed for robot, k in end.world.knowing.items()}
    assert any(owed.values()), "a dependency key was owed to somebody (not vacuous)"
    for robot, versions in owed.items():
        assert all(end.world.knowing[robot].kb.store.has(f) for f in end.world.facts
                   if f.ident in versions)


def test_the_sample_with_knowledge_bases_to_a_small_bound_has_no_violation():
    report = explore(knowing(2), Bounds(depth=4, losses=1, kills=1, budget=60.0))
    assert report.violations == [], report.violations[0]
    assert report.complete and report.continued > 500, report.covered()


def test_a_lost_or_duplicated_fact_still_reaches_each_teammate_once():
    for bounds in (Bounds(depth=3, losses=1, budget=60.0),
                   Bounds(depth=3, duplicates=1, budget=60.0)):
        report = explore(telling(2), bounds)
        assert report.violations == [], report.violations[0]
        assert report.complete and report.continued > 50


def test_a_knowledge_base_that_ignores_nacks_is_found(monkeypatch):
    monkeypatch.setattr(KnowledgeBase, "_on_nack", lambda self, msg: None)
    report = explore(telling(2), Bounds(depth=2, losses=1, budget=60.0))
    assert report.violations, "a lost version nobody sends again"
    found = report.violations[0]
    assert found.prop == "knowledge", found
    assert "never got" in found.detail and any(s.startswith("lose") for s in found.trace)


def handing_everything(self, msg):
    """KnowledgeBase._on_fact without its checks of numbers and identities (planted):
    every version received is handed to the behaviours."""
    if self.robot in msg.recipients:
        for fact in msg.facts:
            self.store.fuse(fact)
            self._took(fact)


def test_a_knowledge_base_that_hands_a_version_twice_is_found(monkeypatch):
    monkeypatch.setattr(KnowledgeBase, "_on_fact", handing_everything)
    report = explore(telling(2), Bounds(depth=2, duplicates=1, budget=60.0))
    assert report.violations and report.violations[0].prop == "knowledge once"
    assert "twice" in report.violations[0].detail


def test_bite_explore_knowledge_says_what_it_covered(capsys):
    assert explore_main(["--knowledge", "--robots", "2", "--depth", "3",
                         "--budget", "20"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("explored ") and last.endswith(": 0 violations")


def test_a_knowledge_counterexample_is_shortened_and_replayed_by_bite_sim(
        tmp_path, capsys, monkeypatch):
    """The NACK-less knowledge base from the start of the run: the steps to the lost
    version, shortened, written with `knowledge on`, and replayed by bite_sim: broken
    while the defect is there, mended without it."""
    from bite.tools.sim import main as sim_main
    real = KnowledgeBase._on_nack
    monkeypatch.setattr(KnowledgeBase, "_on_nack", lambda self, msg: None)
    start, prefix = knowing(2), telling(2)
    report = explore(prefix, Bounds(depth=2, losses=1, budget=60.0))
    found = report.violations[0]
    steps = prefix.taken + tuple(zip(found.steps, found.trace))
    short, again = shorten(start, steps, "knowledge", 120.0)
    assert again is not None and again[0] == "knowledge" and len(short) < len(steps)
    path = tmp_path / "lost.trace"
    path.write_text(Trace(SAMPLE_PLAN, start.team, "knowledge", again[1],
                          short, knowledge=True).text())
    assert parse(path.read_text()).knowledge
    assert sim_main(["--replay", str(path)]) == 1
    assert capsys.readouterr().out.strip().splitlines()[-1] == \
        f"FAILED: {path} breaks 'knowledge'"
    monkeypatch.setattr(KnowledgeBase, "_on_nack", real)
    assert sim_main(["--replay", str(path)]) == 0
    assert "no longer breaks 'knowledge'" in capsys.readouterr().out
