"""The README's datagram team channel with a master per robot, its commands as typed: the
roster written with its heredoc (its addresses mapped to two ports of this host), then for
each robot, against a master of its own, `roslaunch bite robot.launch ... transport:=udp
roster:=...` and `rosrun bite bite_mission --team <robot> --record <robot>.bag`, and at the
end `bite_report robot1.bag robot2.bag`. Nobody shares a master, so only the datagrams
carry the team; the mission ends with both robots "plan finished". Datagrams that are not
bite's, or bite frames that hold no team message, sent to robot1's port meanwhile, are
counted and ignored."""
import os
import re
import socket
import subprocess

from bite.team.datagrams import frames
from rosprocs import free_port, free_udp_port, kill_naming, wait_until

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
ROBOTS = ("robot1", "robot2")


def readme_commands():
    """The paragraph's sh blocks: the roster's heredoc, then robot1's two commands, then
    the report."""
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as handle:
        text = handle.read()
    start = text.index("**The datagram team channel, and a master per robot.**")
    blocks = re.findall(r"```sh\n(.*?)```", text[start:text.index("### When robots fail")],
                        re.S)
    roster, robot1, report = blocks
    launch, mission = [line for line in robot1.splitlines() if line.strip()]
    return roster, launch, mission, report.strip()


def robot1_log(home) -> str:
    return "".join(p.read_text(errors="replace") for p in home.glob("log/*/robot1-bite-*.log"))


def test_the_readmes_master_per_robot_as_typed(tmp_path):
    roster_text, launch_line, mission_line, report_line = readme_commands()
    ports = {robot: free_udp_port() for robot in ROBOTS}
    for robot, address in (("robot1", "10.0.0.11:7411"), ("robot2", "10.0.0.12:7411")):
        assert address in roster_text
        roster_text = roster_text.replace(address, f"127.0.0.1:{ports[robot]}")
    home = tmp_path / "ros_home"
    base = dict(os.environ, ROS_HOME=str(home))
    assert subprocess.run(["bash", "-c", roster_text], cwd=tmp_path, env=base).returncode == 0
    launches, missions, logs = [], {}, {}
    try:
        for robot in ROBOTS:
            port = free_port()
            env = dict(base, ROS_MASTER_URI=f"http://127.0.0.1:{port}")
            log = open(tmp_path / f"{robot}-launch.log", "w")
            launches.append(subprocess.Popen(
                ["bash", "-c", launch_line.replace("robot:=robot1", f"robot:={robot}")],
                cwd=tmp_path, env=env, stdout=log, stderr=subprocess.STDOUT,
                start_new_session=True))
            missions[robot] = subprocess.Popen(
                ["bash", "-c", mission_line.replace("robot1", robot)], cwd=tmp_path,
                env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                start_new_session=True)
        listening = wait_until(lambda: "team channel over UDP" in robot1_log(home), 60,
                               step=0.2)
        junk = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        junk.sendto(b"not a bite frame", ("127.0.0.1", ports["robot1"]))
        junk.sendto(frames(1, b"\xff" * 40)[0], ("127.0.0.1", ports["robot1"]))
        junk.close()
        for robot, process in missions.items():
            logs[robot], _ = process.communicate(timeout=300)
    finally:
        for process in launches + list(missions.values()):
            if process.poll() is None:
                os.killpg(process.pid, 2)
        for process in launches:
            process.wait(timeout=60)
        kill_naming(str(home))
    assert listening, robot1_log(home)[-3000:]
    for robot in ROBOTS:
        assert missions[robot].returncode == 0, logs[robot][-3000:]
        assert "mission OK: 1 robots" in logs[robot], logs[robot][-3000:]
        assert re.search(rf"{robot}\s+halt\s+plan finished", logs[robot]), logs[robot]
        # it decided with its teammate, whom only the datagrams carried
        assert re.search(rf"{robot}\s+decided\s+patrol \[robot1,robot2\]", logs[robot])
    said = robot1_log(home)
    assert "ignoring team messages (foreign)" in said, said[-3000:]
    assert "ignoring team messages (malformed)" in said, said[-3000:]
    assert wait_until(lambda: all((tmp_path / f"{r}.bag").exists() for r in ROBOTS), 30)
    report = subprocess.run(["bash", "-c", report_line], cwd=tmp_path, env=base,
                            capture_output=True, text=True)
    assert report.returncode == 0, report.stderr
    page = (tmp_path / "report.html").read_text()
    assert "robot1" in page and "robot2" in page
