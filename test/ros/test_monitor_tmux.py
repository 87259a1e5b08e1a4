"""bite_monitor in tmux against a live 3-robot run shows each robot's current stack."""
import os
import re
import shutil
import subprocess
import time

import pytest

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))


def capture(session):
    return subprocess.run(["tmux", "capture-pane", "-p", "-t", session], capture_output=True,
                          text=True).stdout


@pytest.mark.skipif(shutil.which("tmux") is None, reason="needs tmux")
def test_monitor_shows_every_robots_stack(free_port):
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{free_port}")
    launch = subprocess.Popen(["roslaunch", "-p", str(free_port), "--no-summary", "bite",
                               "sample.launch", "robots:=3", "time_scale:=1"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    session = f"bite-monitor-{free_port}"
    try:
        subprocess.run(["tmux", "new-session", "-d", "-s", session, "-x", "160", "-y", "40",
                        "env", f"ROS_MASTER_URI={env['ROS_MASTER_URI']}",
                        f"PATH={os.environ['PATH']}", "rosrun", "bite", "bite_monitor"],
                       check=True, env=env)
        # Wait for the screen the assertions describe, not for an earlier one: robot1 and
        # robot2 can show move_to_destination while robot3 still expands initialize.
        wanted = "initialize[robot1,robot2,robot3] > move_to_destination"
        deadline, screen = time.time() + 90, ""
        while time.time() < deadline:
            screen = capture(session)
            rows = [l for l in screen.splitlines() if re.match(r"robot\d", l)]
            if len(rows) == 3 and all(wanted in r and "MONITORING" in r for r in rows):
                break
            time.sleep(0.5)
        rows = [l for l in screen.splitlines() if re.match(r"robot\d", l)]
        assert [r.split()[0] for r in rows] == ["robot1", "robot2", "robot3"], screen
        for row in rows:
            assert wanted in row, screen
            assert "MONITORING" in row, screen
        assert "last decisions:" in screen and "move_to_destination" in screen
    finally:
        subprocess.run(["tmux", "kill-session", "-t", session], capture_output=True)
        os.killpg(launch.pid, 2)
        launch.wait(timeout=60)
