"""What the script-driven ROS tests share: waiting for an event with a deadline, a
roscore of a test's own on a free port, helper nodes run from a script of the test's,
and ending every process a test started.

roscore's rosmaster and rosout, and the nodes roslaunch starts, each run in a process
group of their own, so killing the group a test started leaves them running; they are
found instead by a marker in their arguments (the test's ROS_HOME, which each names in
its log path)."""
import os
import pathlib
import signal
import socket
import subprocess
import sys
import time
import xmlrpc.client
from typing import Callable, Dict, List

import rosgraph

from bite.tools.procs import processes_naming


def wait_until(what: Callable[[], bool], seconds: float, step: float = 0.1) -> bool:
    """Whether `what()` came true within `seconds`, asking every `step` seconds."""
    end = time.time() + seconds
    while time.time() < end:
        if what():
            return True
        time.sleep(step)
    return False


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def free_udp_port() -> int:
    """A UDP port nothing listens on now (a roster's, for a robot's datagrams)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def start_roscore(port: int, env: Dict[str, str], caller: str) -> subprocess.Popen:
    """A roscore on `port`, returned once its master answers (30 s at most)."""
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    master = rosgraph.Master(caller, master_uri=env["ROS_MASTER_URI"])
    assert wait_until(master.is_online, 30), "roscore did not start"
    return core


def kill_naming(marker: str) -> None:
    """SIGKILL every process whose arguments contain `marker`."""
    for pid, _args in processes_naming(marker):
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass                                       # it ended meanwhile


def kill_group(process: subprocess.Popen) -> None:
    """SIGKILL the process group `process` leads (started with start_new_session), and
    reap it."""
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=10)


def kill_master(core: subprocess.Popen, port: int, home: pathlib.Path) -> None:
    """A roscore, and the rosmaster and rosout it started (in groups of their own; rosout
    is found by `home`, the ROS_HOME it names in its log path)."""
    masters = processes_naming(f"rosmaster --core -p {port}") + [
        (pid, args) for pid, args in processes_naming(str(home)) if "__name:=rosout" in args]
    kill_group(core)
    for pid, _args in masters:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass                                       # it ended meanwhile


class HelperNodes:
    """A roscore of a test's own on `port`, and nodes run from `script` (its first
    argument names the node's role), each writing what it says to `<role>.out` in
    `home`. A context manager: leaving it ends them all and the master."""

    def __init__(self, script: str, home: pathlib.Path, port: int, caller: str,
                 **env: str) -> None:
        self.script, self.home, self.port, self.caller = script, home, port, caller
        self.uri = f"http://127.0.0.1:{port}"
        self.env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_HOME=str(home), **env)
        self.core = start_roscore(port, self.env, caller)
        self.procs: Dict[str, subprocess.Popen] = {}

    def start(self, role: str, *args: str) -> subprocess.Popen:
        """Node `role` (with `args`), its stdin a pipe for the test to write to."""
        self.procs[role] = subprocess.Popen(
            [sys.executable, self.script, role, *args], env=self.env,
            stdout=open(self.home / f"{role}.out", "w"), stderr=subprocess.STDOUT,
            stdin=subprocess.PIPE, text=True, start_new_session=True)
        return self.procs[role]

    def tell(self, role: str, line: str) -> None:
        self.procs[role].stdin.write(line + "\n")
        self.procs[role].stdin.flush()

    def said(self, role: str) -> str:
        path = self.home / f"{role}.out"
        return path.read_text() if path.exists() else ""

    def restart_master(self) -> None:
        kill_master(self.core, self.port, self.home)
        self.core = start_roscore(self.port, self.env, self.caller)

    def state(self) -> List[list]:
        """The master's [publishers, subscribers, services], as getSystemState says."""
        _code, _message, state = xmlrpc.client.ServerProxy(self.uri).getSystemState(
            self.caller)
        return state

    def close(self) -> None:
        for process in self.procs.values():
            kill_group(process)
        kill_master(self.core, self.port, self.home)

    def __enter__(self) -> "HelperNodes":
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()
