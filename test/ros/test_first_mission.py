"""The README's "Your first mission in 10 minutes", step for step: bite_create_pkg, its
Scan replaced by the README's behaviour that drives the robot on cmd_vel (and
geometry_msgs added to package.xml, wait_for_listeners to team.launch, as it says),
catkin_make, roslaunch team.launch, bite_mission recording beside it, bite_report."""
import os
import re
import subprocess

from rosprocs import free_port, wait_until

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))


def readme_section():
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as handle:
        text = handle.read()
    start = text.index("## Your first mission in 10 minutes")
    return text[start:text.index("\n## ", start + 10)]


def sh(command, cwd, env, timeout=300):
    return subprocess.run(["bash", "-c", command], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout)


def test_the_readmes_first_mission_drives_its_robots_and_is_recorded(tmp_path):
    section = readme_section()
    [behavior] = re.findall(r"```python\n(.*?)```", section, re.S)
    dependency = re.search(r"`(<exec_depend>geometry_msgs</exec_depend>)`", section).group(1)
    listeners = re.search(r'`(<param name="/bite/wait_for_listeners" value="2"/>)`',
                          section).group(1)
    ws = tmp_path / "ws"
    (ws / "src").mkdir(parents=True)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}",
               ROS_HOME=str(tmp_path / "ros_home"))
    made = sh(f"rosrun bite bite_create_pkg my_mission {ws}/src --robots 3", tmp_path, env)
    assert made.returncode == 0, made.stderr
    package = ws / "src" / "my_mission"
    (package / "src" / "scan.py").write_text(behavior)
    xml = (package / "package.xml").read_text()
    (package / "package.xml").write_text(xml.replace("</package>", f"  {dependency}\n</package>"))
    launch = (package / "launch" / "team.launch").read_text()
    (package / "launch" / "team.launch").write_text(
        launch.replace("<launch>\n", f"<launch>\n  {listeners}\n", 1))
    build = sh("catkin_make > build.log 2>&1 || (tail -30 build.log; exit 1)", ws, env)
    assert build.returncode == 0, build.stdout
    setup = f"source {ws}/devel/setup.bash && "
    log = open(tmp_path / "launch.log", "w")
    team = subprocess.Popen(["bash", "-c", setup + f"exec roslaunch -p {port} my_mission "
                             "team.launch"], env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        observed = sh(setup + "rosrun bite bite_mission --team robot1,robot2,robot3 "
                      "--record run.bag", tmp_path, env, timeout=240)
    finally:
        os.killpg(team.pid, 15)
        team.wait(timeout=60)
    assert observed.returncode == 0, observed.stdout[-2000:] + observed.stderr[-2000:]
    assert "mission OK: 3 robots" in observed.stdout
    assert wait_until(lambda: (tmp_path / "run.bag").exists(), 30), "the bag is where bite_mission ran"
    logs = "".join(p.read_text(errors="replace")
                   for p in (tmp_path / "ros_home").rglob("robot*-scan*.log"))
    for robot in ("robot1", "robot2", "robot3"):
        assert f"[{robot} Scan] scanning: turning on /{robot}/cmd_vel" in logs
    report = sh(setup + "rosrun bite bite_report run.bag -o report.html", tmp_path, env)
    assert report.returncode == 0, report.stderr
    assert "robot3" in (tmp_path / "report.html").read_text()
