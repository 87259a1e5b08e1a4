"""The ROS master dies mid-mission and does not come back (script-driven: rostest owns
its master, this test must kill one).

A roscore of the test's own, the 3-robot sample started against it, the roscore killed
once the team has decided a few times: every robot says MASTER_LOST, halts not ok with
`ROS master lost` within /bite/master_timeout plus 5 s, every process of the run ends,
and no log holds a traceback.
"""
import os
import signal
import socket
import subprocess
import time

import rosgraph

TIMEOUT = 5.0     # /bite/master_timeout for the run


def free_port():
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_until(what, deadline, step=0.1):
    while time.time() < deadline:
        if what():
            return True
        time.sleep(step)
    return False


def run_processes(marker):
    out = subprocess.run(["ps", "-eo", "pid,args"], capture_output=True, text=True).stdout
    return [line for line in out.splitlines() if marker in line and "ps -eo" not in line]


def kill_master(core, port, home):
    """The roscore, and the rosmaster and rosout it started (in groups of their own)."""
    masters = run_processes(f"rosmaster --core -p {port}") + [
        line for line in run_processes(str(home)) if "__name:=rosout" in line]
    os.killpg(core.pid, signal.SIGKILL)
    for line in masters:
        os.kill(int(line.split()[0]), signal.SIGKILL)
    core.wait(timeout=10)


def test_the_team_halts_cleanly_when_the_master_does_not_come_back(tmp_path):
    port = free_port()
    home = tmp_path / "ros_home"
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_HOME=str(home))
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    launch = None
    try:
        master = rosgraph.Master("/test_master_loss", master_uri=env["ROS_MASTER_URI"])
        assert wait_until(master.is_online, time.time() + 30), "roscore did not start"
        subprocess.run(["rosparam", "set", "/bite/master_timeout", str(TIMEOUT)], env=env,
                       check=True, timeout=30)
        log = open(tmp_path / "launch.log", "w+")
        launch = subprocess.Popen(["roslaunch", "bite", "sample.launch", "robots:=3",
                                   "time_scale:=2", "output:=screen"], env=env, stdout=log,
                                  stderr=subprocess.STDOUT, start_new_session=True)

        def text():
            log.flush()
            return (tmp_path / "launch.log").read_text()
        assert wait_until(lambda: text().count("decided") >= 6, time.time() + 90), text()
        kill_master(core, port, home)
        killed = time.time()

        def halted():
            return sum("ROS master lost" in line and " halt " in line
                       for line in text().splitlines()) == 3
        assert wait_until(halted, killed + TIMEOUT + 5), \
            "every robot halts within the master timeout plus 5 s\n" + text()
        assert wait_until(lambda: launch.poll() is not None, time.time() + 60), \
            "the launch did not end by itself\n" + text()
        out = text()
        halts = [line for line in out.splitlines() if " halt " in line]
        for robot in ("robot1", "robot2", "robot3"):
            assert any(robot in line and "master_lost" in line for line in
                       out.splitlines()), f"{robot} said MASTER_LOST\n{out}"
            assert any(robot in line and "ROS master lost" in line for line in halts), out
        assert wait_until(lambda: not run_processes(str(home)), time.time() + 20), \
            run_processes(str(home))
        tracebacks = [str(path) for path in home.rglob("*.log")
                      if "Traceback" in path.read_text(errors="replace")]
        assert "Traceback" not in out and tracebacks == [], tracebacks or out
    finally:
        if launch is not None and launch.poll() is None:
            os.killpg(launch.pid, signal.SIGKILL)
        if core.poll() is None:
            kill_master(core, port, home)
        for line in run_processes(str(home)):
            os.kill(int(line.split()[0]), signal.SIGKILL)
