"""A robot left out of its team's decisions again and again (a teammate that cannot hear
it holds it failed: a one-way silence, a TCP connection stalled for tens of seconds)
merges back later each time, so the team does not merge and restart its behaviours four
times a second for as long as the silence lasts; and a robot that holds the finished
half of its team failed still sees that half halt."""
import pytest

from bite.team import causes
from bite.engine import HALTED, MONITORING, Engine, EngineConfig
from bite.sim.faults import Fault, healed_problems
from bite.engine.mergebackoff import MergeBackoff
from bite.team.messages import (HEARTBEAT, READY, CallAllocate, EngineEvent, Halt, Send,
                           TeamMsg)
from bite.sim.simulation import Simulation
from helpers import sample_plan

PLAN = sample_plan()
ROBOTS = ["robot1", "robot2", "robot3", "robot4"]


def test_the_wait_doubles_while_it_keeps_happening_and_is_none_after_a_quiet_spell():
    backoff = MergeBackoff(first=0.2, longest=4.0)
    waits = [backoff.delay("e1", t) for t in (0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 16.0)]
    assert waits == [0.0, 0.2, 0.4, 0.8, 1.6, 3.2, 4.0, 4.0, 4.0]
    assert backoff.delay("e2", 16.5) == 0.0, "each entry has its own"
    assert backoff.delay("e1", 16.0 + 8.5) == 0.0, "after twice the longest wait, at once"


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("sender", ["robot4", "robot2"])
def test_a_long_one_way_silence_makes_a_few_merges_not_hundreds(seed, sender):
    # (before: 216 to 500 MERGE events in these 30 s, every robot merging four times a
    # second; the behaviours of the sample at time scale 3 end at once after each merge).
    # Nobody hears `sender`, which hears them all: a robot only one teammate cannot hear
    # is vouched for by the others and not declared (bite.engine.liveness)
    sim = Simulation(PLAN, ROBOTS, seed=seed, time_scale=3)
    for receiver in ROBOTS:
        if receiver != sender:
            sim.cut(sender, receiver, 10.0, 40.0)
    assert sim.run(until=3000) and sim.halted_ok()
    merges = [t for t in sim.lines(kind="MERGE") if 10.0 <= t.time <= 45.0]
    assert len(merges) <= 60, len(merges)
    assert healed_problems(sim, [Fault("one-way", (sender,), 10.0, 40.0)]) == []


def beat(sender, now, phase=MONITORING, heard=()):
    return TeamMsg(sender=sender, kind=HEARTBEAT, phase=phase, heard=tuple(heard),
                   stamp=now)


def test_a_robot_that_holds_the_finished_half_failed_finishes_too():
    """robot4 took robot1 and robot2 for failed; they finished the plan with robot3 and
    do not hear robot4. Their halted heartbeats still count: half the team finished
    while robot4 was apart, so it finishes (before, it dropped them, ran on, and waited
    for ever once they had gone quiet)."""
    config = EngineConfig()
    engine = Engine("robot4", PLAN, ROBOTS, config)
    mine = [a.msg for a in engine.start(0.0) if isinstance(a, Send) and a.msg.kind == READY][0]
    for peer in ROBOTS[:3]:
        out = engine.on_message(TeamMsg(sender=peer, kind=READY, barrier=mine.barrier,
                                        team=tuple(ROBOTS)), 0.01)
    call = [a for a in out if isinstance(a, CallAllocate)][0]
    engine.on_allocate_answer(call.request, "move_to_destination", ROBOTS, "", 0.02)
    assert engine.phase == MONITORING
    now = 0.0
    while now < 3 * config.failure_timeout:
        now += 0.2
        # (robot3 does not hear them either: nobody vouches for them, bite.engine.liveness)
        engine.on_message(beat("robot3", now, heard=("robot3", "robot4")), now)
        engine.on_tick(now)
    assert engine.failed == {"robot1", "robot2"}
    out = []
    for peer in ("robot1", "robot2"):
        out += engine.on_message(beat(peer, now, HALTED, heard=("robot1", "robot2",
                                                                "robot3")), now)
    assert engine.phase == HALTED
    assert [(h.ok, h.cause) for h in out if isinstance(h, Halt)] == \
        [(True, causes.PLAN_FINISHED)]
    assert [e.cause for e in out if isinstance(e, EngineEvent) and e.kind == "MERGE"] == \
        [causes.FINISHED_APART]
