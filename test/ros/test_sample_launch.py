"""sample.launch refuses a team larger than its includes (32 robots) with one message,
and starts no robot: before, robots:=40 started 32 and the mission waited for the rest."""
import os
import subprocess

from rosprocs import free_port


def test_sample_launch_refuses_more_robots_than_it_starts(tmp_path):
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}",
               ROS_HOME=str(tmp_path))
    run = subprocess.run(["roslaunch", "-p", str(port), "--no-summary", "bite",
                          "sample.launch", "robots:=40"], env=env, capture_output=True,
                         text=True, timeout=120)
    said = [line for line in run.stdout.splitlines() + run.stderr.splitlines()
            if line.startswith("bite_mission:")]
    assert said == ["bite_mission: the launch file starts robot1..robot32 at most, not 40; "
                    "give robots:=32 or fewer, or write a launch file with more includes "
                    "of bite's robot.launch"], run.stdout[-2000:]
    assert "process[robot" not in run.stdout, "no robot was started"


def test_the_readmes_multi_machine_launch_puts_a_robot_on_its_machine():
    """The README's snippet, as a user copies it: roslaunch assigns every node of robot2
    to the machine it names, and robot1's to this one."""
    import re
    import roslaunch.config
    import roslaunch.xmlloader
    readme = open(os.path.join(os.path.dirname(__file__), "..", "..", "README.md"),
                  encoding="utf-8").read()
    section = readme[readme.index("### Multi-machine operation"):]
    snippet = re.search(r"```xml\n(.*?)```", section, re.S).group(1)
    config = roslaunch.config.ROSLaunchConfig()
    roslaunch.xmlloader.XmlLoader().load_string(snippet, config, verbose=False)
    config.assign_machines()
    where = {n.namespace + n.name: (n.machine.name, n.machine.address) for n in config.nodes}
    assert where == {"/robot1/bite": ("", "localhost"),
                     "/robot2/bite": ("rover_b", "10.0.0.12")}
