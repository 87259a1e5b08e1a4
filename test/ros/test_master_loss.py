"""The ROS master dies mid-mission (script-driven: rostest owns its master, these tests
must kill one).

A roscore of the test's own and the 3-robot sample started against it. Killed for good
once the team has decided a few times: every robot says MASTER_LOST, halts not ok with
`ROS master lost` within /bite/master_timeout plus 5 s, every process of the run ends,
and no log holds a traceback. Killed and started again 3 s later on the same port: every
process registers again with the new master, the story is exact and every robot halts
with `plan finished`.
"""
import os
import subprocess
import time
from contextlib import contextmanager

import pytest

from rosprocs import free_port, kill_group, kill_master, kill_naming, processes_naming, \
    start_roscore, wait_until

TIMEOUT = 5.0     # /bite/master_timeout for the run


# rospy's own report of a connection to a peer that failed while it was being set up
# (tcpros_base's connect): the peer was ending, or reset a second connection to the same
# publisher that two updates from the master started at once. rospy handles it itself.
ROSPY_CONNECT = ("Unable to initiate TCP/IP socket to",
                 "Unknown error initiating TCP/IP socket to")
# rospy's exceptions for a connection to a node that is shutting down, or ended mid-way
PEER_ENDING = ("rospy.exceptions.TransportInitError: remote error reported: node shutting "
               "down",
               "rosgraph.network.ROSHandshakeException: connection from sender terminated "
               "before handshake header received. 0 bytes were received. Please check "
               "sender for additional details.")


def exceptions(log):
    """Each traceback in a log, as (the line that opened it, its exception line: the first
    line after 'Traceback (most recent call last):' that is not indented)."""
    found, opened = [], None
    for line in log.splitlines():
        if "Traceback (most recent call last):" in line:
            opened = line
        elif opened is not None and line and not line[0].isspace():
            found.append((opened, line))
            opened = None
    if opened is not None:
        found.append((opened, "a traceback cut off at the end of the log"))
    return found


def rospy_connect_failure(opened, exception):
    """Whether a traceback is rospy's report of a failed connection set-up to a peer."""
    return any(text in opened for text in ROSPY_CONNECT) or exception in PEER_ENDING


def start_core(port, env):
    return start_roscore(port, env, "/test_master_loss")


class Run:
    """A roscore of the test's own on a free port and the 3-robot sample against it."""

    def __init__(self, tmp_path):
        self.port = free_port()
        self.home = tmp_path / "ros_home"
        self.env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{self.port}",
                        ROS_HOME=str(self.home))
        self.path = tmp_path / "launch.log"
        self.log = open(self.path, "w+")
        self.core = start_core(self.port, self.env)
        self.launch = None

    def start(self, knowledge="true"):
        self.launch = subprocess.Popen(
            ["roslaunch", "bite", "sample.launch", "robots:=3", "time_scale:=2",
             "output:=screen", f"knowledge:={knowledge}"], env=self.env, stdout=self.log, stderr=subprocess.STDOUT,
            start_new_session=True)
        assert wait_until(lambda: self.text().count("decided") >= 6, 90), \
            self.text()

    def text(self):
        self.log.flush()
        return self.path.read_text()

    def kill_master(self):
        kill_master(self.core, self.port, self.home)

    def ended(self, seconds):
        return wait_until(lambda: self.launch.poll() is not None, seconds)

    def tracebacks(self):
        """Each traceback in the run's logs (file and exception) but rospy's own reports
        of a connection to a peer that failed while being set up: all the robots end
        within moments, and a node whose connection to a publisher just dropped may be
        told of that publisher again (the master's update for another node that left)
        and connect to a node already shutting down (CI: robot3's BITE, to robot2's
        knowledge base); at the start two updates may connect to one publisher at once,
        and it resets one (CI: robot1's BITE)."""
        # (a master that lives to the end may log its own tracebacks of nodes that
        # ended before it told them of a publisher: rosmaster's, not the run's)
        return [f"{path}: {exception}" for path in self.home.rglob("*.log")
                if path.name != "master.log"
                for opened, exception in exceptions(path.read_text(errors="replace"))
                if not rospy_connect_failure(opened, exception)]

    def services(self):
        """The services the master knows now (empty when it does not answer)."""
        done = subprocess.run(["rosservice", "list"], env=self.env, capture_output=True,
                              text=True, timeout=30)
        return set(done.stdout.split()) if done.returncode == 0 else set()

    def clean_up(self):
        if self.launch is not None:
            kill_group(self.launch)
        if self.core.poll() is None:
            self.kill_master()
        kill_naming(str(self.home))


@contextmanager
def sample_run(tmp_path):
    run = Run(tmp_path)
    try:
        yield run
    finally:
        run.clean_up()


def test_the_team_halts_cleanly_when_the_master_does_not_come_back(tmp_path):
    with sample_run(tmp_path) as run:
        subprocess.run(["rosparam", "set", "/bite/master_timeout", str(TIMEOUT)],
                       env=run.env, check=True, timeout=30)
        run.start()
        run.kill_master()
        killed = time.time()

        def halted():
            return sum("ROS master lost" in line and " halt " in line
                       for line in run.text().splitlines()) == 3
        assert wait_until(halted, killed + TIMEOUT + 5 - time.time()), \
            "every robot halts within the master timeout plus 5 s\n" + run.text()
        assert run.ended(60), "the launch did not end by itself\n" + run.text()
        out = run.text()
        halts = [line for line in out.splitlines() if " halt " in line]
        for robot in ("robot1", "robot2", "robot3"):
            assert any(robot in line and "master_lost" in line for line in
                       out.splitlines()), f"{robot} said MASTER_LOST\n{out}"
            assert any(robot in line and "ROS master lost" in line for line in halts), out
        assert wait_until(lambda: not processes_naming(str(run.home)), 20), \
            processes_naming(str(run.home))
        assert "Traceback" not in out and run.tracebacks() == [], run.tracebacks() or out


@pytest.mark.parametrize("knowledge", ["true", "false"])
def test_the_mission_goes_on_when_a_new_master_comes_back(tmp_path, knowledge):
    """knowledge: each knowledge base in its BITE.py's process, or a node of its own."""
    with sample_run(tmp_path) as run:
        run.start(knowledge)
        run.kill_master()
        time.sleep(3.0)          # the outage itself: the scenario is "back 3 s later"
        run.core = start_core(run.port, run.env)
        wanted = {f"/robot{i}/knowledge/{s}" for i in (1, 2, 3) for s in ("get", "update")}
        assert wait_until(lambda: wanted <= run.services(), 60), \
            f"the knowledge bases' services registered again: {wanted - run.services()}"
        assert run.ended(240), "the launch did not end by itself\n" + run.text()
        out = run.text()
        halts = [line for line in out.splitlines() if " halt " in line]
        for robot in ("robot1", "robot2", "robot3"):
            assert any(robot in line and "plan finished" in line for line in halts), out
            assert any(robot in line and "a new ROS master answers" in line
                       for line in out.splitlines()), f"{robot} registered again\n{out}"
            if knowledge == "true":
                continue          # its knowledge base is in that process: asked above
            # and so did its knowledge base, told by its BITE.py (bite.ros.link.reregister)
            assert any("a new ROS master; registered" in path.read_text(errors="replace")
                       for path in run.home.rglob(f"{robot}-knowledge_base-*.log")), \
                f"{robot}'s knowledge base registered again"
        assert "mission OK" in out, out
        assert "Traceback" not in out and run.tracebacks() == [], run.tracebacks() or out
