"""The standard methods' nodes as a launch file starts them: Allocate.py and Vote.py, a
process each as the original's, StandardMethods.py, both from one, and BITE.py itself,
as robot.launch has it. Each answers the robot's calls with the sample's semantics; started in the root
namespace, as launch files written for the original do, they serve at
/bite/<robot>/<method>."""
import os
import subprocess

import pytest
import rosgraph
import yaml

from rosprocs import kill_group, kill_naming, start_roscore, wait_until

TEAM = ["robot1", "robot2", "robot3", "robot4"]


@pytest.fixture
def master(tmp_path, free_port):
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{free_port}",
               ROS_HOME=str(tmp_path))
    core = start_roscore(free_port, env, "/test_standard_methods")
    api = rosgraph.Master("/test_standard_methods", master_uri=env["ROS_MASTER_URI"])
    started = []

    def launch(scripts, robot):
        """A launch file of the original's style: the root namespace, the robot in args."""
        if scripts == ("BITE.py",):
            here = os.path.join(os.path.dirname(__file__), "main_node_methods.py")
            started.append(subprocess.Popen(["python3", here, robot], env=env,
                                            stdout=subprocess.DEVNULL,
                                            stderr=subprocess.DEVNULL,
                                            start_new_session=True))
            return
        nodes = "".join(f'<node name="bite_{robot}_{script[:-3].lower()}_node" pkg="bite" '
                        f'type="{script}" args="{robot}"/>' for script in scripts)
        path = tmp_path / "methods.launch"
        path.write_text(f"<launch>{nodes}</launch>")
        started.append(subprocess.Popen(["roslaunch", "--wait", str(path)], env=env,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                        start_new_session=True))
    yield env, api, launch
    for process in started + [core]:
        kill_group(process)
    kill_naming(str(tmp_path))       # the master, rosout and the nodes (rosprocs)


def call(env, service, nodes, team):
    out = subprocess.run(["rosservice", "call", service, yaml.safe_dump(
        {"nodes": nodes, "currentTeam": team}, default_flow_style=True)], env=env,
        capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    return yaml.safe_load(out.stdout)


def served(api, names):
    def ready():
        try:
            have = {name for name, _ in api.getSystemState()[2]}
        except (OSError, rosgraph.masterapi.Error):
            return False
        return set(names) <= have
    return ready


@pytest.mark.parametrize("scripts", [("Allocate.py", "Vote.py"), ("StandardMethods.py",),
                                     ("BITE.py",)])
def test_the_standard_methods_answer_for_their_robot(master, scripts):
    env, api, launch = master
    launch(scripts, "robot3")
    names = [f"/bite/robot3/{m}" for m in ("allocate_all", "allocate_separate",
                                           "allocate_half", "vote")]
    assert wait_until(served(api, names), 60), api.getSystemState()[2]
    assert call(env, names[0], ["move", "other"], TEAM) == \
        {"node": "move", "newTeam": TEAM, "params": ""}
    assert call(env, names[1], ["wait", "search"], TEAM) == \
        {"node": "search", "newTeam": ["robot2", "robot3", "robot4"], "params": ""}
    assert call(env, names[2], ["side"], TEAM) == \
        {"node": "side", "newTeam": ["robot3", "robot4"], "params": "right"}
    assert call(env, names[3], ["attack", "initialize"], TEAM) == \
        {"node": "attack", "params": ""}
