"""A robot's settings as its launch file sets them: the heartbeat period, unless set, is
a quarter of the failure timeout, so a large team given a long timeout is not flooded
with heartbeats; one that is set is kept. A private parameter wins over /bite's, and the
node reads both from the master in two questions, not two per setting (each question is
a connection of its own, seconds long across a lossy link)."""
import os
import pathlib
import subprocess
import sys

import pytest
import rosgraph

from bite.ros import settings
from rosprocs import kill_master, start_roscore


def read(**params):
    """BITE.py's settings with these /bite/ parameters and no others."""
    return settings.read_settings(["bite", "robot1", "robot1,robot2"], "BITE.py",
                                  need_team=True, param=settings.Parameters({}, params))


def test_by_default_a_robot_beats_twice_a_second():
    made = read()
    assert (made.failure_timeout, made.heartbeat_period) == (2.0, 0.5)


def test_a_longer_failure_timeout_brings_fewer_heartbeats():
    made = read(failure_timeout=15.0)
    assert made.heartbeat_period == 3.75
    assert made.engine_config().heartbeat_period == 3.75


def test_a_heartbeat_period_that_is_set_is_kept():
    made = read(failure_timeout=15.0, heartbeat_period=0.5)
    assert made.engine_config().heartbeat_period == 0.5


def test_a_heartbeat_period_too_long_for_the_timeout_is_refused():
    with pytest.raises(settings.SettingsError, match="heartbeat_period .* less than half"):
        read(failure_timeout=1.0, heartbeat_period=0.5)


def test_a_private_parameter_wins_over_the_teams():
    param = settings.Parameters({"failure_timeout": 4.0}, {"failure_timeout": 15.0,
                                                           "fuse": "priority"})
    assert (param("failure_timeout", 2.0), param("fuse", "latest")) == (4.0, "priority")
    assert param("stop_grace", 2.0) == 2.0


CHILD = """
import sys, rospy
from bite.ros import settings
asked = []
real = rospy.get_param
def counting(name, *default):
    asked.append(name)
    return real(name, *default)
rospy.get_param = counting
rospy.has_param = lambda name: asked.append(name) or real(name, None) is not None
rospy.init_node("bite")
del asked[:]
made = settings.read_settings(["bite", "robot1", "robot1,robot2"], "BITE.py", True)
print(made.failure_timeout, made.heartbeat_period, made.fuse, made.wait_for_listeners,
      made.grace, len(asked))
"""


def test_a_node_reads_its_settings_from_the_master_in_two_questions(free_port, tmp_path):
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{free_port}",
               ROS_HOME=str(tmp_path), ROS_NAMESPACE="robot1")
    core = start_roscore(free_port, env, "/test_settings")
    try:
        master = rosgraph.Master("/test_settings", master_uri=env["ROS_MASTER_URI"])
        master.setParam("/bite/failure_timeout", 15.0)
        master.setParam("/bite/wait_for_listeners", 3)
        master.setParam("/robot1/bite/failure_timeout", 4.0)
        master.setParam("/robot1/bite/fuse", "priority")
        master.setParam("/robot1/bite/ranking", "robot2")
        done = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True,
                              text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        timeout, beat, fuse, listeners, grace, asked = done.stdout.split()
        assert (float(timeout), float(beat), fuse) == (4.0, 1.0, "priority")
        assert (int(listeners), float(grace)) == (3, 2.0)
        assert int(asked) == 2
    finally:
        kill_master(core, free_port, pathlib.Path(tmp_path))
