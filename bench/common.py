"""What every benchmark scenario shares: figures (percentiles, summaries), the launch XML
of N robots on a private master, the scenario that runs it, and the samplers of CPU and
processes the probes use."""
from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from typing import Dict, List, Optional, Tuple

import cpu
from bite.tools.procs import processes_naming


HERE = os.path.dirname(os.path.realpath(__file__))

ROOT = os.path.dirname(HERE)
BENCH = os.path.join(HERE, "bench.py")   # the script a probe runs in

MARKS_VARIABLE = "BITE_BENCH_MARKS"   # the file the benchmark behaviours append marks to

PAUSE_VARIABLE = "BITE_BENCH_PAUSE"   # seconds the fact maker waits between transitions

def pct(values: List[float], q: float) -> Optional[float]:
    if not values:
        return None
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(q * (len(ordered) - 1))))]

def summary(values: List[float], scale: float = 1000.0) -> Dict[str, object]:
    """p50/p95/max in ms (by default) and the number of samples."""
    return {"p50": _r(pct(values, 0.5), scale), "p95": _r(pct(values, 0.95), scale),
            "max": _r(max(values) if values else None, scale), "n": len(values)}

def _r(value: Optional[float], scale: float) -> Optional[float]:
    return None if value is None else round(value * scale, 3)

def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]

def robot_includes(n: int, extra: str = "") -> str:
    team = ",".join(f"robot{i}" for i in range(1, n + 1))
    return "".join(f'''
  <include file="$(find bite)/launch/robot.launch">
    <arg name="robot" value="robot{i}"/><arg name="team" value="{team}"/>
    <arg name="output" value="log"/>{extra}
  </include>''' for i in range(1, n + 1))

def failure_timeout(n: int) -> float:
    """Large teams on 2 cores start slowly and are loaded: give failure detection room
    (the default, 2 s, up to 8 robots). At 32 the start alone keeps both cores busy for
    about a minute (load average 250 and more: each of the 32 main nodes connects to
    the 64 publishers of the team topic, main nodes and knowledge bases): with 15 s, teammates went unheard for 15 s to 56 s,
    and 6 of 8 runs split or gave no verdict in time (2026-12-17); with 30 s, 1 of 3."""
    return 2.0 if n <= 8 else 15.0 if n <= 16 else 30.0

def common_params(n: int) -> str:
    return f'''
  <param name="/bite/failure_timeout" value="{failure_timeout(n)}"/>
  <param name="/bite/startup_grace" value="300"/>
  <param name="/bite/method_timeout" value="300"/>'''

class Scenario:
    """roslaunch on a private master, torn down on exit."""

    def __init__(self, launch_xml: str, port: int, env: Optional[Dict[str, str]] = None
                 ) -> None:
        self.port = port
        # The scenario's own log folder, which every node it starts names in its
        # arguments (__log:=...): roslaunch starts each node in a process group of its
        # own, so a roslaunch killed at the end leaves them running, found by it.
        self.log_dir = f"/tmp/bite-bench-logs-{port}"
        self.env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}",
                        ROS_LOG_DIR=self.log_dir, **(env or {}))
        self.proc = subprocess.Popen(["roslaunch", "-p", str(port), "--no-summary", "-"],
                                     stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, env=self.env,
                                     start_new_session=True, text=True)
        self.proc.stdin.write(launch_xml)
        self.proc.stdin.close()

    def probe(self, *args: str, timeout: float = 900) -> dict:
        # a session of its own, so that its priority can be lowered alone (see lowest_priority)
        done = subprocess.run([sys.executable, BENCH, *args], env=self.env,
                              capture_output=True, text=True, timeout=timeout,
                              start_new_session=True)
        lines = [l for l in done.stdout.splitlines() if l.startswith("{")]
        if done.returncode != 0 or not lines:
            return {"error": (done.stderr or done.stdout)[-800:]}
        return json.loads(lines[-1])

    def close(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        # what outlived it (a 32-robot run that did not end went on taking the cores
        # from the scenarios after it)
        for pid, _args in processes_naming(self.log_dir, f"rosmaster --core -p {self.port} "):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        if not os.environ.get("BENCH_KEEP"):
            shutil.rmtree(self.log_dir, ignore_errors=True)


class BusySampler:
    """Whether a decision waited for messages or for CPU, sampled every few milliseconds:
    the share of the cores busy (/proc/stat, counted in 10 ms ticks, so only a median over
    many windows means much) and the share of the time some runnable task waited for a
    core (the kernel's CPU pressure, /proc/pressure/cpu "some", in microseconds). Reading
    two small files 200 times a second costs this probe well under 1 % of a core."""

    def __init__(self, period: float = 0.005,
                 accounting: Optional[cpu.CpuAccounting] = None) -> None:
        self.period = period
        self.pressure = os.path.exists("/proc/pressure/cpu")
        self.rows: List[Tuple[float, int, int, int]] = []   # time, ticks, idle, waited µs
        self.accounting = accounting           # CPU by kind of process (bench/cpu.py)
        self.cpu_rows: List[Tuple[float, Dict[str, float]]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.wait(self.period):
            with open("/proc/stat") as handle:
                ticks = [int(v) for v in handle.readline().split()[1:9]]
            waited = 0
            if self.pressure:
                with open("/proc/pressure/cpu") as handle:
                    waited = int(handle.readline().rsplit("total=", 1)[1])
            now = time.time()
            self.rows.append((now, sum(ticks), ticks[3] + ticks[4], waited))
            if self.accounting is not None:
                self.cpu_rows.append((now, self.accounting.read()))

    def stop(self) -> None:
        self._stop.set()
        self._thread.join()
        if self.accounting is not None:
            self.accounting.close()

    @classmethod
    def of_this_scenario(cls) -> "BusySampler":
        """A sampler that also counts the CPU of the probe's scenario by kind of process
        (its processes name the probe's master), where control groups can be made."""
        return cls(accounting=cpu.CpuAccounting.open(os.environ["ROS_MASTER_URI"],
                                                     cpu.kind_of))

    def cpu_per_decision(self, windows: List[Tuple[float, float]]) -> dict:
        """CPU by kind of process per window (start, end), or why it is not measured."""
        used = [w for w in (cpu.window(self.cpu_rows, a, b) for a, b in windows) if w]
        if not used:
            return {"unavailable": cpu.unavailable or "no window measured"}
        return cpu.per_transition(used)

    def window(self, start: float, end: float) -> Optional[Tuple[float, Optional[float]]]:
        """(share of the cores busy, share of the time work waited for a core or None)
        between two wall times, from the samples around them; None if not measurable."""
        around = cpu.around([row[0] for row in self.rows], start, end)
        if around is None:
            return None
        first, last = around
        t0, ticks0, idle0, waited0 = self.rows[first]
        t1, ticks1, idle1, waited1 = self.rows[last]
        if ticks1 <= ticks0:
            return None
        waited = (waited1 - waited0) / ((t1 - t0) * 1e6) if self.pressure else None
        return 1 - (idle1 - idle0) / (ticks1 - ticks0), waited

def lowest_priority() -> None:
    """Run this process at the lowest priority. Its nice value alone is not enough: with
    the kernel's autogroup scheduling (on by default) every session gets an equal share
    whatever its nice values, so the session's own value is lowered too (the probe is a
    session leader, see Scenario.probe)."""
    os.nice(19)
    if os.getsid(0) == os.getpid():
        try:
            with open("/proc/self/autogroup", "w") as autogroup:
                autogroup.write("19")
        except OSError:
            pass                            # no autogroup scheduling here

def proc_cpu(pid: int) -> float:
    """CPU seconds of all of a process's threads, to the nanosecond (the scheduler's own
    account; /proc/PID/stat counts 10 ms ticks, too coarse for a fraction of a percent).
    Threads that end between two readings are not counted; in the idle scenario none do."""
    total = 0
    for task in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{task}/schedstat") as handle:
                total += int(handle.read().split()[0])
        except OSError:
            pass                     # a thread that just ended
    return total / 1e9

def robot_pids(robot: str) -> Dict[str, int]:
    import rosgraph
    import rosnode
    import xmlrpc.client
    master = rosgraph.Master("/bench_idle")
    pids = {}
    for node in rosnode.get_node_names(f"/{robot}"):
        try:
            uri = master.lookupNode(node)
            pids[node] = xmlrpc.client.ServerProxy(uri).getPid("/bench_idle")[2]
        except Exception:  # noqa: BLE001 - a node that just ended
            pass
    return pids

def tree_rss(root_pid: int) -> int:
    """Resident memory of a process and all its descendants, in bytes."""
    children: Dict[int, List[int]] = {}
    rss: Dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/status") as handle:
                text = handle.read()
        except OSError:
            continue
        fields = dict(line.split(":", 1) for line in text.splitlines() if ":" in line)
        pid, ppid = int(entry), int(fields.get("PPid", "0").strip())
        children.setdefault(ppid, []).append(pid)
        rss[pid] = int(fields.get("VmRSS", "0 kB").split()[0]) * 1024
    total, stack = 0, [root_pid]
    while stack:
        pid = stack.pop()
        total += rss.get(pid, 0)
        stack.extend(children.get(pid, []))
    return total
