"""A teammate's late READY, at a barrier this robot has decided, is answered with a COMMIT
by the two teammates that follow the sender in name order, not by everyone; the others
answer only if it comes again a retry period later (those answers did not reach it). At
32 robots every teammate answered each late READY: 45 COMMITs a second on the team topic
for about one READY, each read by the whole team (bench scale 32, 2026-12-17)."""
import pytest

from bite.engine.barrierbook import first_answerers
from bite.engine import MONITORING, Engine, EngineConfig
from bite.team.messages import COMMIT, READY, CallAllocate, Send, TeamMsg
from helpers import sample_plan

ROBOTS = ["robot1", "robot2", "robot3", "robot4", "robot5"]


def test_the_two_that_follow_the_sender_answer_round_the_team():
    assert first_answerers("robot2", tuple(ROBOTS)) == ("robot3", "robot4")
    assert first_answerers("robot5", tuple(ROBOTS)) == ("robot1", "robot2")
    assert first_answerers("robot4", ("robot1", "robot2", "robot3")) == \
        ("robot1", "robot2"), "one the team left out is answered too"
    assert first_answerers("robot1", ("robot1", "robot2")) == ("robot2",)


def decided(robot: str):
    """`robot` has completed the first barrier with the whole team and runs its entry:
    the engine and the barrier."""
    engine = Engine(robot, sample_plan(), ROBOTS, EngineConfig())
    mine = [a.msg for a in engine.start(0.0) if isinstance(a, Send) and a.msg.kind == READY][0]
    out = []
    for peer in ROBOTS:
        if peer != robot:
            out = engine.on_message(TeamMsg(sender=peer, kind=READY, barrier=mine.barrier,
                                            team=tuple(ROBOTS)), 0.01)
    call = [a for a in out if isinstance(a, CallAllocate)][0]
    engine.on_allocate_answer(call.request, "move_to_destination", ROBOTS, "", 0.02)
    assert engine.phase == MONITORING
    return engine, mine.barrier


def commits(actions) -> list:
    return [a.msg for a in actions if isinstance(a, Send) and a.msg.kind == COMMIT]


@pytest.mark.parametrize("robot,answers_first", [("robot3", True), ("robot4", True),
                                                 ("robot5", False), ("robot1", False)])
def test_a_late_ready_is_answered_at_once_by_two_and_by_all_when_it_comes_again(
        robot, answers_first):
    engine, barrier = decided(robot)
    late = TeamMsg(sender="robot2", kind=READY, barrier=barrier, team=tuple(ROBOTS))
    first = commits(engine.on_message(late, 1.0))
    assert bool(first) == answers_first
    assert not commits(engine.on_message(late, 1.05)), "a copy within the retry period"
    again = commits(engine.on_message(late, 1.0 + engine.config.retry_period + 0.01))
    assert again, "it came again a retry period later: everyone answers"
    for answer in first + again:
        assert answer.barrier == barrier and set(answer.team) == set(ROBOTS)
