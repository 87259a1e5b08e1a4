"""The simulated runs of bench/sim_vs_ros.py are judged as test_netns judges a ROS run
(bench/lossy.py): a robot whose main node had not started STARTUP seconds in never came
up for bite_mission, which ends the mission once the others halted; one that starts
while they still run comes back and is waited for."""
import os
import sys
from types import SimpleNamespace

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
import lossy  # noqa: E402
from bite.runs.story import STARTUP  # noqa: E402


def sim_of(**robots):
    """A stand-in Simulation: each robot (first_started, halted_at or None)."""
    return SimpleNamespace(now=3600.0, trace=[], robots={
        name: SimpleNamespace(first_started=start, alive=start is not None,
                              halted=None if end is None else
                              SimpleNamespace(ok=True, cause="plan_finished"),
                              halted_at=end or 0.0)
        for name, (start, end) in robots.items()})


def test_robots_that_start_in_time_are_all_waited_for():
    sim = sim_of(robot1=(0.0, 50.0), robot2=(0.0, 51.0), robot3=(12.0, 52.0))
    assert lossy.came_up(sim) == ["robot1", "robot2", "robot3"]
    assert lossy.finish_time(sim) == 52.0


def test_a_robot_not_started_in_time_never_came_up_and_the_others_end_the_run():
    late = STARTUP + 10.0
    sim = sim_of(robot1=(0.0, STARTUP + 5.0), robot2=(0.0, STARTUP + 6.0),
                 robot3=(late, 500.0), robot4=(None, None))
    assert lossy.came_up(sim) == ["robot1", "robot2"]
    assert lossy.outcome(sim) == "halted"
    assert lossy.finish_time(sim) == STARTUP + 6.0


def test_a_late_robot_that_starts_while_the_others_run_is_waited_for():
    sim = sim_of(robot1=(0.0, 90.0), robot2=(0.0, 91.0), robot3=(40.0, 120.0),
                 robot4=(130.0, 140.0))
    assert lossy.came_up(sim) == ["robot1", "robot2", "robot3"]
    assert lossy.finish_time(sim) == 120.0


def test_robots_that_came_up_and_never_halted_are_churn():
    sim = sim_of(robot1=(0.0, None), robot2=(0.0, 40.0), robot3=(None, None))
    assert lossy.outcome(sim) == "churn"
    assert lossy.finish_time(sim) == 3600.0
