"""bite_mission's verdict: a robot that never came up fails the mission, one that came up
and died does not (the team goes on without it, by design). Before, both were "gone"
and a mission whose far host never started its robots (40 % loss: its roslaunch could
not reach the master) ended OK with half the team."""
from bite.ros.nodes.mission import STARTUP, Mission, judged


def mission_where_robot1_is_gone(seen: bool) -> Mission:
    mission = Mission(["robot1", "robot2"], quiet=True)
    mission.halted["robot2"] = True          # finished the plan
    mission.gone.add("robot1")
    if seen:
        mission.seen.add("robot1")
    mission.done.set()
    return mission


def test_a_robot_that_never_came_up_fails_the_mission():
    ok, _healed, problems = judged(mission_where_robot1_is_gone(seen=False), sample=False)
    assert ok and problems == [f"robot1: its BITE node never came up (nothing connected "
                               f"within {STARTUP:.0f} s)"]


def test_a_robot_that_came_up_and_died_is_no_problem():
    ok, _healed, problems = judged(mission_where_robot1_is_gone(seen=True), sample=False)
    assert ok and problems == []
