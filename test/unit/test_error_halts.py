"""A teammate that halted with an error (a behaviour that gave up, a method without an
answer) did not finish the plan: the team goes on without it, as without a robot that
stopped, and it never counts toward "half the team finished" (which ends the plan for a
robot that was apart from the finished half)."""
from bite.team import causes
from bite.engine import HALTED, MONITORING, Engine, EngineConfig
from bite.engine.config import HALTED_NOT_OK
from bite.team.messages import (HEARTBEAT, READY, CallAllocate, EngineEvent, Halt, Send,
                           TeamMsg)
from helpers import sample_plan

PLAN = sample_plan()
ROBOTS = ["robot1", "robot2", "robot3", "robot4"]


def beat(sender, now, phase=MONITORING, heard=()):
    return TeamMsg(sender=sender, kind=HEARTBEAT, phase=phase, heard=tuple(heard),
                   stamp=now)


def monitoring_robot4():
    """robot4 running move_to_destination with the whole team."""
    engine = Engine("robot4", PLAN, ROBOTS, EngineConfig())
    mine = [a.msg for a in engine.start(0.0) if isinstance(a, Send) and a.msg.kind == READY][0]
    for peer in ROBOTS[:3]:
        out = engine.on_message(TeamMsg(sender=peer, kind=READY, barrier=mine.barrier,
                                        team=tuple(ROBOTS)), 0.01)
    call = [a for a in out if isinstance(a, CallAllocate)][0]
    engine.on_allocate_answer(call.request, "move_to_destination", ROBOTS, "", 0.02)
    assert engine.phase == MONITORING
    return engine


def events(out, kind):
    return [a for a in out if isinstance(a, EngineEvent) and a.kind == kind]


def test_a_teammate_that_halted_with_an_error_is_declared_failed_at_once():
    engine = monitoring_robot4()
    out = engine.on_message(beat("robot2", 0.5, HALTED_NOT_OK), 0.5)
    failures = events(out, "FAILURE")
    assert [(e.cause, e.team) for e in failures] == [(causes.ROBOT_STOPPED, ("robot2",))]
    assert engine.failed == {"robot2"}
    # its later heartbeats (it lingers) do not readmit it
    for now in (0.7, 0.9, 1.1):
        out = engine.on_message(beat("robot2", now, HALTED_NOT_OK), now)
        assert not events(out, "READMIT")
    assert engine.failed == {"robot2"} and engine.phase == MONITORING


def test_error_halts_do_not_make_half_the_team_finished():
    """As test_merge_backoff's robot4 that holds the finished half failed, but of the
    two, only robot1 finished the plan: robot2 halted with an error. One of four
    finished: robot4 goes on (it finished too when both had)."""
    engine = monitoring_robot4()
    now = 0.0
    while now < 3 * EngineConfig().failure_timeout:
        now += 0.2
        engine.on_message(beat("robot3", now, heard=("robot3", "robot4")), now)
        engine.on_tick(now)
    assert engine.failed == {"robot1", "robot2"}
    out = engine.on_message(beat("robot2", now, HALTED_NOT_OK, heard=ROBOTS[:3]), now)
    out += engine.on_message(beat("robot1", now, HALTED, heard=ROBOTS[:3]), now)
    assert engine.phase != HALTED
    assert not [a for a in out if isinstance(a, Halt)]
    assert not events(out, "MERGE")


def test_a_robot_halting_with_an_error_says_so_in_its_heartbeats():
    engine = Engine("robot1", PLAN, ROBOTS, EngineConfig(max_restarts=0))
    out = engine.start(0.0)
    mine = [a.msg for a in out if isinstance(a, Send) and a.msg.kind == READY][0]
    for peer in ROBOTS[1:]:
        out = engine.on_message(TeamMsg(sender=peer, kind=READY, barrier=mine.barrier,
                                        team=tuple(ROBOTS)), 0.01)
    call = [a for a in out if isinstance(a, CallAllocate)][0]
    out = engine.on_allocate_answer(call.request, "", ROBOTS, "", 0.02)   # no answer
    halts = [a for a in out if isinstance(a, Halt)]
    assert halts and not halts[0].ok
    beats = [a.msg for a in out + engine.on_tick(0.5)
             if isinstance(a, Send) and a.msg.kind == HEARTBEAT]
    assert beats and {b.phase for b in beats} == {HALTED_NOT_OK}
    assert engine.phase == HALTED     # what the robot's own status says
