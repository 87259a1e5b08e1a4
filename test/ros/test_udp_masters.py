"""The datagram team channel with a master per part of the team: two masters on one host
(two ports), robot1 and robot2 on the first, robot3 on the second, every address from one
roster file. Nobody shares a master, so only the datagrams carry the team; the sample
mission ends with every robot "plan finished", each part watched by its own bite_mission.
Datagrams that are not bite's, or bite frames that hold no team message, sent to robot1's
port meanwhile, are counted and ignored."""
import os
import re
import socket
import subprocess

from bite.team.datagrams import frames
from rosprocs import free_port, kill_naming, wait_until

LAUNCH = """<launch>
{robots}
  <node name="mission" pkg="bite" type="bite_mission" output="screen" required="true"
        args="--team {watched} --result {result}"/>
</launch>
"""
ROBOT = """  <include file="$(find bite)/launch/robot.launch">
    <arg name="robot" value="{robot}"/>
    <arg name="team" value="robot1,robot2,robot3"/>
    <arg name="time_scale" value="5"/>
    <arg name="transport" value="udp"/>
    <arg name="roster" value="{roster}"/>
  </include>"""


def robot1_log(home) -> str:
    return "".join(p.read_text(errors="replace") for p in home.glob("log/*/robot1-bite-*.log"))


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def test_two_masters_one_roster_one_team(tmp_path):
    ports = {robot: free_udp_port() for robot in ("robot1", "robot2", "robot3")}
    roster = tmp_path / "team.roster"
    roster.write_text("".join(f"{r}: 127.0.0.1:{p}\n" for r, p in ports.items()))
    parts = {"a": ("robot1", "robot2"), "b": ("robot3",)}
    launches, logs = {}, {}
    home = tmp_path / "ros_home"
    try:
        for part, robots in parts.items():
            launch = tmp_path / f"{part}.launch"
            launch.write_text(LAUNCH.format(
                robots="\n".join(ROBOT.format(robot=r, roster=roster) for r in robots),
                watched=",".join(robots), result=tmp_path / f"{part}.result"))
            port = free_port()
            env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}",
                       ROS_HOME=str(home))
            logs[part] = open(tmp_path / f"{part}.log", "w")
            launches[part] = subprocess.Popen(
                ["roslaunch", "-p", str(port), "--no-summary", str(launch)], env=env,
                stdout=logs[part], stderr=subprocess.STDOUT, start_new_session=True)
        listening = wait_until(lambda: "team channel over UDP" in robot1_log(home), 60,
                               step=0.2)
        junk = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        junk.sendto(b"not a bite frame", ("127.0.0.1", ports["robot1"]))
        junk.sendto(frames(1, b"\xff" * 40)[0], ("127.0.0.1", ports["robot1"]))
        junk.close()
        done = wait_until(lambda: all((tmp_path / f"{p}.result").exists() for p in parts),
                          240, step=0.5)
    finally:
        for process in launches.values():
            os.killpg(process.pid, 2)
        for process in launches.values():
            process.wait(timeout=60)
        kill_naming(str(home))
    output = {part: (tmp_path / f"{part}.log").read_text(errors="replace") for part in parts}
    assert listening and done, output["a"][-2000:] + output["b"][-2000:]
    said = robot1_log(home)
    assert "ignoring team messages (foreign)" in said, said[-3000:]
    assert "ignoring team messages (malformed)" in said, said[-3000:]
    for part, robots in parts.items():
        verdict = (tmp_path / f"{part}.result").read_text()
        assert verdict.startswith("OK"), (verdict, output[part][-3000:])
        for robot in robots:
            assert re.search(rf"{robot}\s+halt\s+plan finished", output[part]), output[part]
