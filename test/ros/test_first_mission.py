"""The README's "Your first mission in 10 minutes", every command as the README types it:
bite_create_pkg, bite_check, bite_sim, its Scan replaced by the README's behaviour that
drives the robot on cmd_vel (geometry_msgs added to package.xml, wait_for_listeners to
team.launch, as it says), catkin_make, roslaunch team.launch with bite_mission recording and
bite_monitor watching beside it, rostest, bite_report.

HOME is the test's folder, so `~/catkin_ws` is a workspace of the test's own, and
ROS_MASTER_URI names a free port, where roslaunch starts its master (no `-p`)."""
import os
import re
import subprocess
from typing import List

from rosprocs import free_port, wait_until

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))


def readme_section() -> str:
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as handle:
        text = handle.read()
    start = text.index("## Your first mission in 10 minutes")
    return text[start:text.index("\n## ", start + 10)]


def readme_commands(section: str) -> List[str]:
    """Each line of the section's sh blocks, its trailing comment left out."""
    lines = []
    for block in re.findall(r"```sh\n(.*?)```", section, re.S):
        for line in block.splitlines():
            command = re.sub(r"\s+#.*$", "", line).strip()
            if command:
                lines.append(command)
    return lines


def command(commands: List[str], start: str) -> str:
    [found] = [c for c in commands if c.startswith(start)]
    return found


def sh(line, cwd, env, timeout=300):
    return subprocess.run(["bash", "-c", line], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout)


def tmux_screen(session: str) -> str:
    return subprocess.run(["tmux", "capture-pane", "-p", "-t", session], capture_output=True,
                          text=True).stdout


def test_the_readmes_first_mission_as_typed(tmp_path):
    section = readme_section()
    commands = readme_commands(section)
    [behavior] = re.findall(r"```python\n(.*?)```", section, re.S)
    dependency = re.search(r"`(<exec_depend>geometry_msgs</exec_depend>)`", section).group(1)
    listeners = re.search(r'`(<param name="/bite/wait_for_listeners" value="2"/>)`',
                          section).group(1)
    port = free_port()
    env = dict(os.environ, HOME=str(tmp_path), ROS_MASTER_URI=f"http://127.0.0.1:{port}",
               ROS_HOME=str(tmp_path / "ros_home"))
    (tmp_path / "catkin_ws" / "src").mkdir(parents=True)
    made = sh(command(commands, "rosrun bite bite_create_pkg"), tmp_path, env)
    assert made.returncode == 0, made.stderr
    package = tmp_path / "catkin_ws" / "src" / "my_mission"
    checked = sh(command(commands, "rosrun bite bite_check"), tmp_path, env)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    simulated = sh(command(commands, "rosrun bite bite_sim"), tmp_path, env)
    assert simulated.returncode == 0, simulated.stdout[-2000:] + simulated.stderr[-2000:]
    (package / "src" / "scan.py").write_text(behavior)
    xml = (package / "package.xml").read_text()
    (package / "package.xml").write_text(xml.replace("</package>", f"  {dependency}\n</package>"))
    launch = (package / "launch" / "team.launch").read_text()
    (package / "launch" / "team.launch").write_text(
        launch.replace("<launch>\n", f"<launch>\n  {listeners}\n", 1))
    build_line = command(commands, "cd ~/catkin_ws && catkin_make")
    build = sh(build_line.replace("catkin_make", "catkin_make > build.log 2>&1", 1), tmp_path,
               env)
    assert build.returncode == 0, (tmp_path / "catkin_ws" / "build.log").read_text()[-3000:]
    setup = "source ~/catkin_ws/devel/setup.bash && "
    log = open(tmp_path / "launch.log", "w")
    team = subprocess.Popen(["bash", "-c", setup + "exec " +
                             command(commands, "roslaunch my_mission")], cwd=tmp_path,
                            env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    session = f"first-mission-{port}"
    monitor = command(commands, "rosrun bite bite_monitor")
    try:
        subprocess.run(["tmux", "new-session", "-d", "-s", session, "-x", "160", "-y", "40",
                        "bash", "-c", setup + monitor], check=True, env=env, cwd=tmp_path)
        observed = sh(setup + command(commands, "rosrun bite bite_mission"), tmp_path, env,
                      timeout=240)
        screen = tmux_screen(session)
    finally:
        subprocess.run(["tmux", "kill-session", "-t", session], capture_output=True)
        os.killpg(team.pid, 15)
        team.wait(timeout=60)
    assert observed.returncode == 0, observed.stdout[-2000:] + observed.stderr[-2000:]
    assert "mission OK: 3 robots" in observed.stdout
    rows = [line.split()[0] for line in screen.splitlines() if re.match(r"robot\d ", line)]
    assert rows == ["robot1", "robot2", "robot3"], screen
    assert wait_until(lambda: (tmp_path / "run.bag").exists(), 30), "the bag is where bite_mission ran"
    logs = "".join(p.read_text(errors="replace")
                   for p in (tmp_path / "ros_home").rglob("robot*-scan*.log"))
    for robot in ("robot1", "robot2", "robot3"):
        assert f"[{robot} Scan] scanning: turning on /{robot}/cmd_vel" in logs
    tested = sh(setup + command(commands, "rostest my_mission"), tmp_path, env)
    assert tested.returncode == 0, tested.stdout[-3000:]
    assert "* FAILURES: 0" in tested.stdout and "did not generate" not in tested.stdout
    report = sh(setup + command(commands, "rosrun bite bite_report"), tmp_path, env)
    assert report.returncode == 0, report.stderr
    assert "robot3" in (tmp_path / "report.html").read_text()
