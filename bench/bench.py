#!/usr/bin/env python3
"""`make bench`: BITE on real ROS against the floor of this machine.

Every scenario runs on its own private master (roslaunch -p PORT, launch XML fed on stdin)
and is measured by a probe process inside that master, which prints one JSON object.
Figures (p50/p95 and sample counts) go to bench/results.json and bench/RESULTS.md.

  floor      one-hop latency of a small message between two processes (ping-pong / 2)
  exchange N the messages of one decision alone, by processes that do nothing else; with
             --rounds, those of the whole architecture; with --cheapest, at the lowest
             cost any implementation could reach (bench/exchange.py)
  team N     the toggle plan (bench/plans/toggle.xml) on N robots: decision latency from
             the fact that ends an entry (stamped where made) to every robot's DECISION;
             start latency from each robot's DECISION to its new process in run() (the
             slowest robot of the transition); team messages per transition and per
             knowledge update; how busy the cores were while the team decided
  decisions  the whole-architecture floor and the team with 2 pre-started launchers, for
             2, 4 and 8 robots in one run: latency and CPU per decision by kind of process
             (bench/cpu.py); alone it updates those rows of results.json and RESULTS.md
  few        bench/plans/few.xml on 8 robots: a key only 2 of them need; FACT messages and
             recipients per update against the robots interested at the time (from the
             plan and each robot's running entries); alone it updates its part
  idle       CPU of one robot's processes while it monitors a plan that does not change
  scale N    the sample mission at a high time scale: completed, wall time, peak memory
  memory N   the sample mission with 2 pre-started launchers per robot: the proportional
             set size (PSS) of each robot's processes, by kind (bench/memory.py); alone
             (`bench.py memory`) it updates that part of results.json and RESULTS.md
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
from typing import Dict, List, Optional, Tuple

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import cpu  # noqa: E402  (bench/cpu.py, next to this file)
import memory  # noqa: E402  (bench/memory.py, next to this file)


MARKS_VARIABLE = "BITE_BENCH_MARKS"   # the file the benchmark behaviours append marks to
PAUSE_VARIABLE = "BITE_BENCH_PAUSE"   # seconds the fact maker waits between transitions

# ----------------------------------------------------------------- helpers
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


def common_params(n: int) -> str:
    """Large teams on 2 cores start slowly and are loaded: give failure detection room."""
    timeout = 2.0 if n <= 8 else 15.0
    return f'''
  <param name="/bite/failure_timeout" value="{timeout}"/>
  <param name="/bite/startup_grace" value="300"/>
  <param name="/bite/method_timeout" value="300"/>'''


class Scenario:
    """roslaunch on a private master, torn down on exit."""

    def __init__(self, launch_xml: str, port: int, env: Optional[Dict[str, str]] = None
                 ) -> None:
        self.port = port
        self.env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", **(env or {}))
        self.proc = subprocess.Popen(["roslaunch", "-p", str(port), "--no-summary", "-"],
                                     stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, env=self.env,
                                     start_new_session=True, text=True)
        self.proc.stdin.write(launch_xml)
        self.proc.stdin.close()

    def probe(self, *args: str, timeout: float = 900) -> dict:
        # a session of its own, so that its priority can be lowered alone (see lowest_priority)
        done = subprocess.run([sys.executable, __file__, *args], env=self.env,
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


# ------------------------------------------------------------------ probes
def probe_floor(samples: int) -> dict:
    """Ping-pong through an echo process on the same master: one hop = RTT / 2."""
    import rospy
    from std_msgs.msg import Float64
    echo = subprocess.Popen([sys.executable, __file__, "echo"])
    rospy.init_node("bench_floor")
    got: List[float] = []
    event = threading.Event()

    def on_pong(msg: Float64) -> None:
        got.append((time.time() - msg.data) / 2)
        event.set()
    pub = rospy.Publisher("/bench/ping", Float64, queue_size=10, tcp_nodelay=True)
    rospy.Subscriber("/bench/pong", Float64, on_pong, tcp_nodelay=True)
    deadline = time.time() + 30
    while (pub.get_num_connections() == 0 or len(got) == 0) and time.time() < deadline:
        event.clear()
        pub.publish(Float64(time.time()))
        event.wait(0.2)
    got.clear()
    for _ in range(samples):
        event.clear()
        pub.publish(Float64(time.time()))
        event.wait(1.0)
        time.sleep(0.005)
    echo.terminate()
    return {"one_hop_ms": summary(got)}


# the exchange floors make bench measures, as (rounds, cheapest), in RESULTS.md's order
EXCHANGE_VARIANTS = ((False, False), (True, False), (False, True), (True, True))


def exchange_flags(rounds: bool, cheapest: bool) -> List[str]:
    """The probe-exchange options of one variant."""
    return ["--rounds"] * rounds + ["--cheapest"] * cheapest


def probe_exchange(n: int, count: int, rounds: bool = False,
                   cheapest: bool = False) -> dict:
    """The decision's message exchange alone (bench/exchange.py) for n robots; with
    `rounds`, the messages of the rest of the architecture too; `cheapest`: with the
    cheapest barrier (READYs to one member, its COMMIT to all) instead of BITE's, and
    every message written without a queue."""
    sys.path.insert(0, HERE)
    import exchange
    sampler = BusySampler.of_this_scenario()
    got = exchange.probe(n, count, rounds=rounds, cheapest=cheapest)
    sampler.stop()
    return {"robots": n, "rounds": rounds, "cheapest": cheapest,
            "latency_ms": summary(got["samples"]),
            "cpu_per_decision": sampler.cpu_per_decision(got["windows"])}


def run_echo() -> int:
    import rospy
    from std_msgs.msg import Float64
    rospy.init_node("bench_echo")
    pub = rospy.Publisher("/bench/pong", Float64, queue_size=10, tcp_nodelay=True)
    rospy.Subscriber("/bench/ping", Float64, pub.publish, tcp_nodelay=True)
    rospy.spin()
    return 0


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


def probe_team(n: int, observed: int, transitions: int) -> dict:
    """Decision and start latency over `transitions` measured transitions, after
    `observed` ones during which the probe also reads the team topic.

    The team topic's figures (messages per transition and per update, READY send stamps
    for the breakdown) need a subscriber there, and that subscriber is one more
    connection every READY is written to and one more process taking every message: it
    slows the decisions it watches, as a recorder of the team topic would. So those
    transitions are reported on their own, and the headline latencies come from the
    transitions after the probe left the team topic."""
    import rospy
    from bite.msg import Event, TeamMessage
    from bite.srv import Update
    # Every figure comes from stamps taken where things happened (send stamps, marks), so
    # the probe's own delays never enter them; at the lowest priority it takes no CPU
    # from the robots while they decide.
    lowest_priority()
    rospy.init_node("bench_team")
    robots = [f"robot{i}" for i in range(1, n + 1)]
    lock = threading.Lock()
    decisions: Dict[str, List[float]] = {r: [] for r in robots}
    runs: Dict[str, List[float]] = {r: [] for r in robots}
    made: List[float] = []
    halted = set()
    traffic: Dict[str, int] = {}
    recipients: List[int] = []
    live_facts = [0]                   # FACT messages sent as updates were made
    versions = set()                   # the updates (fact versions) they carried
    readies: Dict[str, List[float]] = {r: [] for r in robots}   # send stamps, next: only
    fact_sent: List[float] = []        # a FACT carrying a termination fact (A/B True)

    def on_event(msg: Event) -> None:
        with lock:
            if msg.kind == "DECISION" and msg.barrier.startswith("next:"):
                decisions[msg.robot].append(msg.stamp.to_sec())
            elif msg.kind == "HALT":
                halted.add(msg.robot)

    marks_file = os.environ[MARKS_VARIABLE]
    marks_read = [0]

    def read_marks() -> None:
        """Take in the lines the behaviours appended since the last call."""
        if not os.path.exists(marks_file):
            return
        with open(marks_file) as handle:
            handle.seek(marks_read[0])
            text = handle.read()
        complete = text[:text.rfind("\n") + 1]
        marks_read[0] += len(complete.encode())
        for line in complete.splitlines():
            robot, _node, kind, stamp = line.split()
            with lock:
                (made.append if kind == "made" else runs[robot].append)(float(stamp))

    def on_team(msg: TeamMessage) -> None:
        with lock:
            traffic[msg.kind] = traffic.get(msg.kind, 0) + 1
            if msg.kind == "FACT" and not msg.catchup:
                recipients.append(len(msg.recipients))
                live_facts[0] += 1
                versions.update((f.origin, f.clock) for f in msg.facts)
                if any(f.key in ("A", "B") and f.value == "True" for f in msg.facts):
                    fact_sent.append(msg.stamp.to_sec())
            elif msg.kind == "READY" and msg.barrier.startswith("next:") and \
                    msg.sender in readies:
                readies[msg.sender].append(msg.stamp.to_sec())

    def all_decided(t: float) -> bool:
        return all(any(d > t for d in decisions[r]) for r in robots)

    subs = [rospy.Subscriber(f"/{r}/bite/events", Event, on_event, queue_size=1000)
            for r in robots]
    team_sub = rospy.Subscriber("/bite/team", TeamMessage, on_team, queue_size=10000)
    sampler = BusySampler.of_this_scenario()
    began = time.time()
    total = observed + transitions
    deadline = began + 120 + 20 * n + (5 + n) * total
    window: Dict[str, int] = {}
    n_observed = 0
    per_update = 0.0
    while time.time() < deadline:
        read_marks()
        with lock:
            # made[0] includes the start-up; made[1..observed] are observed
            leave = team_sub is not None and len(made) > observed and \
                all_decided(made[observed])
            finished = len(made) >= total + 2
        if leave:
            team_sub.unregister()
            team_sub = None
            with lock:
                window, n_observed = dict(traffic), len(made)
                per_update = live_facts[0] / max(1, len(versions))
        if finished:
            break
        time.sleep(0.1)
    if team_sub is not None:       # the observed phase never ended: use what it saw
        with lock:
            window, n_observed = dict(traffic), len(made)
            per_update = live_facts[0] / max(1, len(versions))
    rospy.wait_for_service("/robot1/knowledge/update", timeout=30)
    rospy.ServiceProxy("/robot1/knowledge/update", Update)("Finished", "True")
    while time.time() < deadline + 60 and len(halted) < n:
        time.sleep(0.1)
    read_marks()
    sampler.stop()
    for sub in subs:
        sub.unregister()

    def latencies(facts: List[float], breakdown: bool) -> dict:
        decision_lat, start_lat, total_lat, busy, waiting = [], [], [], [], []
        windows = []
        to_channel, to_readies, to_decisions = [], [], []
        for t in facts:
            firsts = [next((d for d in decisions[r] if d > t), None) for r in robots]
            if None in firsts:
                continue
            last_decision = max(firsts)
            decision_lat.append(last_decision - t)
            shares = sampler.window(t, last_decision)
            windows.append((t, last_decision))
            if shares is not None:
                busy.append(shares[0])
                if shares[1] is not None:
                    waiting.append(shares[1])
            # where the time goes: made -> its FACT on the team topic -> every robot's
            # READY sent -> every robot's DECISION (send stamps, one clock on one machine)
            sent = next((f for f in fact_sent if f > t), None)
            ready = [next((s for s in readies[r] if s > t), None) for r in robots]
            if breakdown and sent is not None and None not in ready and \
                    max(ready) <= last_decision:
                to_channel.append(sent - t)
                to_readies.append(max(ready) - sent)
                to_decisions.append(last_decision - max(ready))
            # each robot's new process may enter run() before a slower teammate decided
            starts = [next((s for s in runs[r] if s > t), None) for r in robots]
            if None not in starts:
                start_lat.append(max(s - d for s, d in zip(starts, firsts)))
                total_lat.append(max(starts) - t)
        figures = {"transitions": len(decision_lat),
                   "decision_latency_ms": summary(decision_lat),
                   "start_latency_ms": summary(start_lat),
                   "fact_to_all_running_ms": summary(total_lat),
                   "cores_busy_during_decision_percent": summary(busy, 100.0),
                   "cpu_waited_during_decision_percent": summary(waiting, 100.0),
                   "cpu_per_decision": sampler.cpu_per_decision(windows)}
        if breakdown:
            figures["decision_breakdown_ms"] = {
                "made_to_fact_on_team_topic": summary(to_channel),
                "fact_to_last_ready_sent": summary(to_readies),
                "last_ready_to_last_decision": summary(to_decisions)}
        return figures

    with lock:
        headline = latencies(made[observed + 1:total + 1], False)
        watched = latencies(made[1:observed + 1], True)
    barrier_msgs = window.get("READY", 0) + window.get("COMMIT", 0)
    return dict(headline, robots=n, observed=watched,
                team_messages=window,
                barrier_messages_per_transition=round(barrier_msgs / max(1, n_observed), 2),
                fact_messages_per_update=round(per_update, 3),
                recipients_per_fact=round(statistics.mean(recipients), 2)
                if recipients else 0,
                halted=len(halted))


FEW_KEY = "Sighting"      # the key of bench/plans/few.xml that only Watcher depends on


def probe_few(n: int, updates: int) -> dict:
    """bench/plans/few.xml: for each update of FEW_KEY, the FACT messages on the team
    topic that carry it and their recipients, beside the robots interested when it was
    sent, computed here from the plan's dependencies and each robot's running entries
    (its latched bite/status), not from the knowledge base's own routing."""
    import rospy
    from bite.msg import Status, TeamMessage
    from bite.plan import load_plan
    from bite.srv import Update
    lowest_priority()
    rospy.init_node("bench_few")
    plan = load_plan(os.path.join(ROOT, "bench/plans/few.xml"),
                     os.path.join(ROOT, "bench/plans/few-dependencies.xml"))
    robots = [f"robot{i}" for i in range(1, n + 1)]
    lock = threading.Lock()
    # each robot's running entries as its statuses said, with their send stamps: the
    # interested robots of an update are judged at its FACT's send stamp, after the run
    # (this probe runs at the lowest priority, so it may read a status late)
    history: Dict[str, List[Tuple[float, Tuple[str, ...]]]] = {r: [] for r in robots}
    halted = set()
    seen: Dict[Tuple[str, int], dict] = {}          # (origin, clock) -> what was seen

    def on_status(msg: Status) -> None:
        with lock:
            history[msg.robot].append((msg.stamp.to_sec(),
                                       tuple(e.node for e in msg.stack if e.running)))
            if msg.phase == "HALTED":
                halted.add(msg.robot)

    def interested(sender: str, when: float) -> List[str]:
        def running(robot: str) -> Tuple[str, ...]:
            before = [nodes for stamp, nodes in sorted(history[robot]) if stamp <= when]
            return before[-1] if before else ()
        return sorted(r for r in robots if r != sender and any(
            FEW_KEY in plan.dependency_keys(node) for node in running(r)))

    def on_team(msg: TeamMessage) -> None:
        if msg.kind != "FACT" or msg.catchup:
            return
        with lock:
            for fact in msg.facts:
                if fact.key != FEW_KEY:
                    continue
                row = seen.setdefault((fact.origin, fact.clock), {
                    "messages": 0, "recipients": set(), "sender": msg.sender,
                    "sent": msg.stamp.to_sec()})
                row["messages"] += 1
                row["recipients"].update(msg.recipients)

    subs = [rospy.Subscriber(f"/{r}/bite/status", Status, on_status, queue_size=100)
            for r in robots]
    subs.append(rospy.Subscriber("/bite/team", TeamMessage, on_team, queue_size=10000))
    deadline = time.time() + 120 + 10 * n + 2 * updates
    while time.time() < deadline:
        with lock:
            if len(seen) >= updates:
                break
        time.sleep(0.1)
    time.sleep(1.0)              # a retransmission of the last update would still count
    rospy.wait_for_service("/robot1/knowledge/update", timeout=30)
    rospy.ServiceProxy("/robot1/knowledge/update", Update)("Finished", "True")
    while time.time() < deadline + 60 and len(halted) < n:
        time.sleep(0.1)
    for sub in subs:
        sub.unregister()
    with lock:
        rows = list(seen.values())
        for row in rows:
            row["interested"] = interested(row["sender"], row["sent"])
    wrong = [r for r in rows if sorted(r["recipients"]) != r["interested"]]
    return {"robots": n, "updates": len(rows),
            "fact_messages_per_update": round(statistics.mean(r["messages"] for r in rows), 3)
            if rows else None,
            "recipients_per_update": round(statistics.mean(len(r["recipients"]) for r in rows),
                                           2) if rows else None,
            "interested_per_update": round(statistics.mean(len(r["interested"]) for r in rows),
                                           2) if rows else None,
            "interested_robots": sorted({x for r in rows for x in r["interested"]}),
            "updates_sent_to_others_than_the_interested": len(wrong),
            "halted": len(halted)}


def run_few(n: int, updates: int, pause: float) -> dict:
    """bench/plans/few.xml on n robots on a private master, measured by probe-few."""
    xml = f'''<launch>{common_params(n)}
  <param name="/bite/plan_file" value="{ROOT}/bench/plans/few.xml"/>
  <param name="/bite/dependencies_file" value="{ROOT}/bench/plans/few-dependencies.xml"/>
{robot_includes(n)}
</launch>'''
    scenario = Scenario(xml, free_port(), {PAUSE_VARIABLE: str(pause),
                                           "BITE_BENCH_UPDATES": str(updates)})
    figures = scenario.probe("probe-few", str(n), str(updates))
    scenario.close()
    figures["date"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    return figures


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


def probe_idle(seconds: float) -> dict:
    import rospy
    from bite.msg import Status
    rospy.init_node("bench_idle")
    ready = threading.Event()

    def on_status(msg: Status) -> None:
        if msg.phase == "MONITORING":
            ready.set()
    sub = rospy.Subscriber("/robot1/bite/status", Status, on_status)
    ready.wait(120)
    time.sleep(3.0)
    pids = robot_pids("robot1")
    before = {n: proc_cpu(p) for n, p in pids.items()}
    time.sleep(seconds)
    after = {n: proc_cpu(p) for n, p in pids.items()}
    per_node = {n: round(100 * (after[n] - before[n]) / seconds, 3) for n in before}
    del sub
    return {"seconds": seconds, "cpu_percent_of_a_core": per_node,
            "total_percent": round(sum(per_node.values()), 3)}


# ---------------------------------------------------------------- scenarios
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


def run_scale(n: int, scale: float, timeout: float) -> dict:
    port = free_port()
    result = f"/tmp/bite-bench-scale-{n}-{port}.txt"
    xml = f'''<launch>{common_params(n)}
  <include file="$(find bite)/launch/sample.launch">
    <arg name="robots" value="{n}"/><arg name="time_scale" value="{scale}"/>
    <arg name="result" value="{result}"/>
  </include>
</launch>'''
    began = time.time()
    scenario = Scenario(xml, port)
    peak = 0
    while scenario.proc.poll() is None and time.time() - began < timeout:
        peak = max(peak, tree_rss(scenario.proc.pid))
        time.sleep(0.5)
    wall = time.time() - began
    scenario.close()
    verdict = open(result).read().split("\n", 1)[0] if os.path.exists(result) else "none"
    return {"robots": n, "time_scale": scale, "completed": verdict == "OK",
            "verdict": verdict, "wall_s": round(wall, 1),
            "peak_memory_mib": round(peak / 2**20, 1)}


def original_reference(with_expansion: bool) -> float:
    """The original's fixed waits for one vote transition (from the project book): half a 1 Hz
    monitoring poll on average, per barrier one sleep(1) in its loop plus one sleep(1)
    after it, and one sleep(1) before starting behaviours."""
    barriers = 2 if with_expansion else 1
    return 0.5 + barriers * (1.0 + 1.0) + 1.0


# pre-started launchers per robot in the memory runs: as the latency runs, and none (each
# waiting launcher is a rospy process of its own)
MEMORY_PRESTARTS = (2, 0)


def run_memory(n: int, prestart: int, scale: float, timeout: float) -> dict:
    """The sample on n robots with `prestart` launchers each; PSS sampled every second
    until the mission ends (bench/memory.py)."""
    port = free_port()
    xml = f'''<launch>{common_params(n)}
  <param name="/bite/prestart" value="{prestart}"/>
  <include file="$(find bite)/launch/sample.launch">
    <arg name="robots" value="{n}"/><arg name="time_scale" value="{scale}"/>
  </include>
</launch>'''
    began = time.time()
    scenario = Scenario(xml, port)
    snapshots = list(memory.watch(scenario.proc.pid, lambda: scenario.proc.poll() is None
                                  and time.time() - began < timeout))
    scenario.close()
    figures = memory.summarize(snapshots, n)
    figures.update({"robots": n, "prestart": prestart, "time_scale": scale,
                    "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")})
    return figures


RESULTS_JSON = os.path.join(HERE, "results.json")
RESULTS_MD = os.path.join(HERE, "RESULTS.md")


def load_results() -> dict:
    with open(RESULTS_JSON) as handle:
        return json.load(handle)


def save_results(results: dict) -> None:
    """results.json, and RESULTS.md rendered from it."""
    with open(RESULTS_JSON, "w") as handle:
        json.dump(results, handle, indent=2)
    with open(RESULTS_MD, "w") as handle:
        handle.write(render(results))
    print("wrote bench/results.json and bench/RESULTS.md")


def replace_rows(rows: List[dict], new: dict, keys: Tuple[str, ...]) -> None:
    """Put `new` into `rows` in place of the row that matches it on `keys`."""
    for index, row in enumerate(rows):
        if all(row.get(k) == new.get(k) for k in keys):
            rows[index] = new
            return
    rows.append(new)


def main_decisions(args: argparse.Namespace) -> int:
    """Only the decision scenarios that the goals compare: for each team size, the
    whole-architecture floor and the team with pre-started launchers, each with its CPU
    per decision by kind of process (bench/cpu.py), in one run; their rows of
    results.json are replaced and RESULTS.md written again."""
    results = load_results()
    one_hop = (results["floor"].get("one_hop_ms") or {}).get("p50")
    for n in args.robots:
        scenario = Scenario("<launch/>", free_port())
        time.sleep(2.0)
        floor = scenario.probe("probe-exchange", str(n), str(args.transitions), "--rounds")
        scenario.close()
        print("exchange", json.dumps(floor), flush=True)
        replace_rows(results["exchange"], floor, ("robots", "rounds", "cheapest"))
        figures = run_team(n, args.prestart, args.observed, args.transitions, args.pause)
        p50 = (figures.get("decision_latency_ms") or {}).get("p50")
        if one_hop and p50:
            figures["decision_latency_p50_in_floors"] = round(p50 / one_hop, 1)
        figures["date"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
        print("team", n, json.dumps(figures), flush=True)
        replace_rows(results["team"], figures, ("robots", "prestart"))
    save_results(results)
    return 0


def main_few(args: argparse.Namespace) -> int:
    """Only the few-interested scenario: its part of results.json, and RESULTS.md."""
    results = load_results()
    results["few"] = run_few(args.robots, args.updates, args.pause)
    print("few", json.dumps(results["few"]), flush=True)
    save_results(results)
    return 0


def main_memory(args: argparse.Namespace) -> int:
    """Only the memory scenarios: their part of results.json, and RESULTS.md again."""
    results = load_results()
    results["memory"] = [run_memory(n, prestart, args.time_scale, args.timeout)
                         for n in args.robots for prestart in args.prestart]
    results["memory_rospy_floor_mib"] = round((memory.rospy_floor() or 0) / 2**20, 1)
    for figures in results["memory"]:
        print("memory", json.dumps(figures), flush=True)
    save_results(results)
    return 0


def run_team(n: int, prestart: int, observed: int, transitions: int, pause: float) -> dict:
    """The toggle plan on n robots on a private master, measured by probe-team."""
    port = free_port()
    marks = f"/tmp/bite-bench-marks-{port}.txt"
    if os.path.exists(marks):
        os.unlink(marks)
    xml = f'''<launch>{common_params(n)}
  <param name="/bite/prestart" value="{prestart}"/>
  <param name="/bite/plan_file" value="{ROOT}/bench/plans/toggle.xml"/>
  <param name="/bite/dependencies_file" value="{ROOT}/dependencies.xml"/>
  <param name="/bite/wait_for_listeners" value="1"/>
{robot_includes(n)}
</launch>'''
    # an environment variable, inherited by every process roslaunch and BITE start: a
    # parameter would cost each new behaviour a call to the master at the measured moment
    scenario = Scenario(xml, port, {MARKS_VARIABLE: marks, PAUSE_VARIABLE: str(pause * n)})
    figures = scenario.probe("probe-team", str(n), str(observed), str(transitions))
    scenario.close()
    if os.path.exists(marks) and not os.environ.get("BENCH_KEEP"):
        os.unlink(marks)
    figures["prestart"] = prestart
    return figures


def run_idle(seconds: float) -> dict:
    """Two robots holding one entry; robot1's nodes measured by probe-idle."""
    idle = Scenario(f'''<launch>
  <param name="/bite/plan_file" value="{ROOT}/test/plans/hold.xml"/>
  <param name="/bite/dependencies_file" value="{ROOT}/dependencies.xml"/>{robot_includes(2)}
</launch>''', free_port())
    figures = idle.probe("probe-idle", str(seconds))
    idle.close()
    return figures


def main_all(args: argparse.Namespace) -> int:
    results: dict = {"machine": {"host": platform.node(), "cpus": os.cpu_count(),
                                 "python": platform.python_version(),
                                 "kernel": platform.release()},
                     "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")}
    port = free_port()
    floor = Scenario("<launch/>", port)
    time.sleep(2.0)
    results["floor"] = floor.probe("probe-floor", str(args.samples))
    floor.close()
    print("floor", json.dumps(results["floor"]), flush=True)
    results["exchange"] = []
    for n, (rounds, cheapest) in [(n, v) for n in args.team for v in EXCHANGE_VARIANTS]:
        scenario = Scenario("<launch/>", free_port())
        time.sleep(2.0)
        results["exchange"].append(scenario.probe("probe-exchange", str(n),
                                                  str(args.transitions),
                                                  *exchange_flags(rounds, cheapest)))
        scenario.close()
        print("exchange", json.dumps(results["exchange"][-1]), flush=True)
    results["team"] = []
    one_hop = (results["floor"].get("one_hop_ms") or {}).get("p50")
    for n, prestart in [(n, p) for n in args.team for p in args.prestart]:
        figures = run_team(n, prestart, args.observed, args.transitions, args.pause)
        p50 = (figures.get("decision_latency_ms") or {}).get("p50")
        if one_hop and p50:
            figures["decision_latency_p50_in_floors"] = round(p50 / one_hop, 1)
        results["team"].append(figures)
        print("team", n, json.dumps(figures), flush=True)
    results["few"] = run_few(8, 20, 0.3)
    print("few", json.dumps(results["few"]), flush=True)
    results["idle"] = run_idle(args.idle_seconds)
    print("idle", json.dumps(results["idle"]), flush=True)
    results["scale"] = []
    for n in args.scale:
        figures = run_scale(n, args.scale_time_scale, args.scale_timeout)
        results["scale"].append(figures)
        print("scale", json.dumps(figures), flush=True)
    results["memory"] = [run_memory(n, prestart, args.scale_time_scale, args.scale_timeout)
                         for n in args.memory for prestart in MEMORY_PRESTARTS]
    results["memory_rospy_floor_mib"] = round((memory.rospy_floor() or 0) / 2**20, 1)
    for figures in results["memory"]:
        print("memory", json.dumps(figures), flush=True)
    results["original_reference_s"] = {
        "vote_then_leaf": original_reference(False),
        "vote_then_expansion": original_reference(True),
        "measured_by_ROS-ON-DEBIAN_median": 5.59}
    save_results(results)
    return 0


def exchange_figure(results: dict, n: int, rounds: bool, cheapest: bool,
                    figure: str) -> dict:
    """One figure of one exchange floor variant ({} if it was not measured)."""
    return next((e.get(figure) or {} for e in results.get("exchange", [])
                 if e.get("robots") == n and bool(e.get("rounds")) == rounds and
                 bool(e.get("cheapest")) == cheapest), {})


def exchange_latency(results: dict, n: int, rounds: bool, cheapest: bool) -> dict:
    """The latency summary of one exchange floor variant ({} if it was not measured)."""
    return exchange_figure(results, n, rounds, cheapest, "latency_ms")


def render(results: dict) -> str:
    """RESULTS.md from results.json."""
    def fmt(s: dict) -> str:
        if not s or s.get("p50") is None:
            return "n/a"
        return f"p50 {s['p50']} ms, p95 {s['p95']} ms (n={s['n']})"
    m = results["machine"]
    lines = ["# Benchmark results", "",
             f"Written by `make bench` on {results['date']}; machine `{m['host']}`, "
             f"{m['cpus']} CPUs, Python {m['python']}, kernel {m['kernel']}. "
             "Every figure comes from bench/results.json: of that run, but for the parts "
             "measured again alone since (`bench.py decisions`, `memory`, `few`), which "
             "carry the date they were measured.", "",
             "## Floor", "",
             f"One hop of a small message between two processes on one master: "
             f"{fmt(results['floor'].get('one_hop_ms', {}))}.", "",
             "## Floor of a decision: its message exchange alone (bench/exchange.py)", "",
             "n processes on one master do only what a decision needs: the fact reaches "
             "each, each sends its READY to all the others on one topic (the team topic's "
             "message type and publisher settings), and each, holding all READYs, calls "
             "its own vote service. No engine, knowledge base, behaviours, events or "
             "logs. From the fact sent to the last vote answered.", "",
             "'Whole architecture' adds, for each robot, the other processes the "
             "architecture requires (a knowledge base, two behaviour processes) and the "
             "least each must hear in a decision: the fact passed to the knowledge base "
             "and a stop to the running behaviour; after the vote, the DECISION event "
             "(read by the probe), an assignment to the next behaviour process, which "
             "attaches to the knowledge base (the Attach service), and the new stack to "
             "the knowledge base. Still no engine, no logs, no work of its own in any "
             "process: what the architecture costs with rospy on this machine.", "",
             "A robot's own topics are written without a queue, as bite.ros.outbox does; "
             "the team topic has rospy's queued publisher, as bite.ros.channel.", "",
             "'Cheapest' is the lowest any implementation of the architecture could reach "
             "with rospy here: the cheapest barrier there is instead of all to all (every "
             "robot sends its READY to robot1 on a topic of robot1's own, and robot1, "
             "holding them all, sends one COMMIT on the team topic, after which every "
             "robot votes: about 2(n-1) receptions instead of n(n-1)), and every message "
             "written without a queue. BITE does neither (its READYs go on the one team "
             "topic, which a recording holds whole, and no stalled teammate can block "
             "its team messages).", "",
             "| robots | exchange alone | in one-hop floors (p50) | whole architecture "
             "| in one-hop floors (p50) | cheapest: exchange alone | cheapest: "
             "whole architecture |", "|---|---|---|---|---|---|---|"]
    one_hop = (results["floor"].get("one_hop_ms") or {}).get("p50")
    for n in sorted({e.get("robots") for e in results.get("exchange", [])}):
        cells = []
        for rounds, cheapest in EXCHANGE_VARIANTS:
            lat = exchange_latency(results, n, rounds, cheapest)
            cells.append(fmt(lat) if lat else "n/a")
            if not cheapest:
                cells.append(str(round(lat["p50"] / one_hop, 1)
                                 if one_hop and lat.get("p50") else "n/a"))
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    lines += ["", "## Team transitions (bench/plans/toggle.xml)", "",
              "Measured with nobody else on the team topic. The probe reads the team "
              "topic (message counts, READY send stamps) only during the observed "
              "transitions before them, because a reader there (a recorder, too) slows "
              "every decision: those transitions' latency is the column 'observed'.", "",
              "| robots | pre-started launchers | transitions | decision latency | in floors "
              "(p50) | observed: decision latency | start latency (a robot's decision to "
              "its process in run(), slowest robot) | barrier msgs / transition | FACT msgs "
              "/ update | recipients / FACT | measured |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for t in results["team"]:
        if "error" in t:
            lines.append(f"| ? | | error: {t['error'][:80]} | | | | | | | | |")
            continue
        lines.append(f"| {t['robots']} | {t.get('prestart', 0)} | {t['transitions']} | "
                     f"{fmt(t['decision_latency_ms'])}"
                     f" | {t.get('decision_latency_p50_in_floors', 'n/a')} | "
                     f"{fmt((t.get('observed') or {}).get('decision_latency_ms', {}))} | "
                     f"{fmt(t['start_latency_ms'])} | {t['barrier_messages_per_transition']} | "
                     f"{t['fact_messages_per_update']} | {t['recipients_per_fact']} | "
                     f"{t.get('date', results['date'])} |")
    lines += ["", "Where the decision latency goes, in the observed transitions (p50, ms; "
              "send stamps on one clock): the "
              "fact made -> its FACT on the team topic -> the last robot's READY sent -> "
              "the last robot's DECISION; and from the fact made to the last DECISION, the "
              "share of the cores busy (/proc/stat, 10 ms ticks) and of the time some "
              "runnable task waited for a core (CPU pressure), sampled every 5 ms.", "",
              "| robots | pre-started | made -> FACT | FACT -> last READY | last READY -> "
              "last DECISION | cores busy | some task waited for a core |",
              "|---|---|---|---|---|---|---|"]
    for t in results["team"]:
        watched = t.get("observed") or {}
        parts = watched.get("decision_breakdown_ms")
        busy = (watched.get("cores_busy_during_decision_percent") or {}).get("p50")
        waited = (watched.get("cpu_waited_during_decision_percent") or {}).get("p50")
        if parts:
            lines.append(f"| {t['robots']} | {t.get('prestart', 0)} | " + " | ".join(
                str(parts[k].get("p50")) for k in ("made_to_fact_on_team_topic",
                                                   "fact_to_last_ready_sent",
                                                   "last_ready_to_last_decision")) +
                         f" | {busy} % | {waited} %"
                         " |")
    lines += cpu_section(results) + few_section(results)
    idle = results["idle"]
    lines += ["", "## Idle CPU", "",
              f"One robot monitoring a plan with no changes for {idle.get('seconds')} s: "
              f"{idle.get('total_percent')} % of one core in total; per node "
              f"{idle.get('cpu_percent_of_a_core')}.", "",
              "## Scale: the sample mission", "",
              "| robots | time scale | completed | wall time | peak memory (RSS summed "
              "over all processes: shared pages counted once per process) |",
              "|---|---|---|---|---|"]
    for s in results["scale"]:
        lines.append(f"| {s['robots']} | {s['time_scale']} | {s['completed']} "
                     f"({s['verdict']}) | {s['wall_s']} s | {s['peak_memory_mib']} MiB |")
    if results.get("memory"):
        lines += ["", "## Memory per robot (bench/memory.py)", "",
                  "Proportional set size (PSS: each shared page divided among the processes "
                  "that map it) of every process of a robot, at the moment of the sample "
                  "mission when the robots held most; per kind of process, how many a robot "
                  "had then and what one held on average.", "",
                  "| robots | pre-started launchers | measured | PSS per robot (mean, "
                  "largest) | by kind: per robot × MiB each |", "|---|---|---|---|---|"]
        for m in results["memory"]:
            per = m.get("per_robot_mib") or {}
            kinds = "; ".join(f"{k} {v['per_robot']} × {v['each_mib']}"
                              for k, v in (m.get("by_kind") or {}).items())
            lines.append(f"| {m['robots']} | {m['prestart']} | {m.get('date', '')} | "
                         f"{per.get('mean')} MiB, {per.get('max')} MiB | "
                         f"{kinds or m.get('error', '')} |")
        floor = results.get("memory_rospy_floor_mib")
        if floor:
            lines += ["", f"A process that only imports rospy holds {floor} MiB alone "
                      "(bench/memory.py, rospy_floor). A robot has at least five rospy "
                      "processes (BITE.py, KnowledgeBase.py, StandardMethods.py and one per "
                      "running behaviour, two in the sample's deeper levels), so with one "
                      "process per behaviour and per node, as the original's interfaces "
                      f"ask, its floor is about {round(5 * floor)} MiB before any work, and "
                      f"each pre-started launcher adds about {round(floor)} MiB: 120 MiB "
                      "per robot needs no pre-started launchers and behaviours that share "
                      "a process, not leaner code in them."]
    ref = results["original_reference_s"]
    lines += ["", "## The original's design, for reference", "",
              f"Fixed waits of the original per vote transition (its sleeps, from the project book): "
              f"{ref['vote_then_leaf']} s when the new node is a leaf, "
              f"{ref['vote_then_expansion']} s when it expands; its measured median was "
              f"{ref['measured_by_ROS-ON-DEBIAN_median']} s.", ""]
    lines += ["## Goals (issue #21), as measured in this run", ""] + \
        [f"- {text}" for text in goals(results)] + [""]
    return "\n".join(lines)


def exchange_cpu(results: dict, n: int) -> dict:
    """The whole-architecture floor's CPU per decision at n robots ({} if not measured)."""
    return exchange_figure(results, n, True, False, "cpu_per_decision")


def cpu_section(results: dict) -> List[str]:
    """The CPU a decision costs the team, beside the whole-architecture floor's."""
    rows = [t for t in results["team"] if (t.get("cpu_per_decision") or {}).get("by_kind_ms_p50")]
    if not rows:
        return []
    lines = ["", "## CPU per decision (bench/cpu.py)", "",
             "CPU time of every process of the scenario (all threads; processes that "
             "start or end within the window included: each kind of process is a cpuacct "
             "control group) from the fact made to the last robot's DECISION, and for the "
             "whole-architecture floor from the fact sent to the last vote answered; the "
             "probe itself is not counted. Medians over the measured decisions, in ms of one "
             "core (the kinds' medians need not add up to the total's). bench/PROFILE.md "
             "says where it goes inside the nodes.", "",
             "| robots | pre-started | measured | floor: CPU / decision (p50) | BITE: CPU / "
             "decision (p50) | ratio | BITE by kind of process (p50, all robots of a kind) |",
             "|---|---|---|---|---|---|---|"]
    for t in rows:
        mine = t["cpu_per_decision"]
        floor = exchange_cpu(results, t["robots"]).get("total_ms_p50")
        ratio = round(mine["total_ms_p50"] / floor, 2) if floor else "n/a"
        kinds = "; ".join(f"{k} {v}" for k, v in sorted(
            mine["by_kind_ms_p50"].items(), key=lambda kv: -kv[1]) if v >= 0.1)
        lines.append(f"| {t['robots']} | {t.get('prestart', 0)} | {t.get('date', '')} | "
                     f"{floor} ms | {mine['total_ms_p50']} ms | {ratio} | {kinds} |")
    return lines


def few_section(results: dict) -> List[str]:
    """The scenario where a key matters to few robots (bench/plans/few.xml)."""
    few = results.get("few") or {}
    if not few.get("updates"):
        return []
    return ["", "## A key few robots need (bench/plans/few.xml)", "",
            f"{few['robots']} robots; robot1 writes `{FEW_KEY}` {few['updates']} times; only "
            f"the Watcher behaviour depends on it (bench/plans/few-dependencies.xml), which "
            f"the allocation gives to {', '.join(few['interested_robots'])}; no condition "
            "names it. Read from the team topic: FACT messages carrying each update and "
            "their recipients; the interested robots of each update are computed by the "
            "probe from the plan's dependencies and each robot's running entries "
            f"(bite/status) when it was sent. Measured {few.get('date', '')}.", "",
            "| FACT messages / update | recipients / update | interested / update | "
            "updates sent to others than the interested |", "|---|---|---|---|",
            f"| {few['fact_messages_per_update']} | {few['recipients_per_update']} | "
            f"{few['interested_per_update']} | "
            f"{few['updates_sent_to_others_than_the_interested']} |"]


def goals(results: dict) -> List[str]:
    """Each goal of the benchmark issue against this run's figures: met or not."""
    def verdict(ok: bool) -> str:
        return "met" if ok else "NOT met"
    out = []
    for t in results["team"]:
        p50 = (t.get("decision_latency_ms") or {}).get("p50")
        floor = exchange_latency(results, t.get("robots"), True, False).get("p50")
        if t.get("prestart") and p50 is not None and floor:
            bound = 1.5 if t["robots"] >= 8 else 1.3
            out.append(f"Decision latency p50 within {bound}x the whole-architecture floor, "
                       f"{t['robots']} robots (pre-started {t['prestart']}): {p50} ms = "
                       f"{round(p50 / floor, 2)}x the floor's {floor} ms, "
                       f"{verdict(p50 <= bound * floor)}")
    for t in results["team"]:
        mine = (t.get("cpu_per_decision") or {}).get("total_ms_p50")
        floor = exchange_cpu(results, t.get("robots")).get("total_ms_p50")
        if t.get("prestart") and mine is not None and floor:
            out.append(f"CPU per decision within 1.5x the whole-architecture floor's, "
                       f"{t['robots']} robots: {mine} ms = {round(mine / floor, 2)}x the "
                       f"floor's {floor} ms, {verdict(mine <= 1.5 * floor)}")
    for t in results["team"]:
        p50 = (t.get("start_latency_ms") or {}).get("p50")
        if t.get("prestart") and p50 is not None:
            out.append(f"Start latency p50 within 50 ms with pre-started launchers, "
                       f"{t['robots']} robots: {p50} ms, {verdict(p50 <= 50)}")
    few = results.get("few") or {}
    if few.get("updates"):
        ok = few["fact_messages_per_update"] == 1 and \
            few["updates_sent_to_others_than_the_interested"] == 0
        out.append(f"A key {few['interested_per_update']} of {few['robots']} robots need: "
                   f"{few['fact_messages_per_update']} FACT message per update, "
                   f"{few['recipients_per_update']} recipients per update, updates whose "
                   f"recipients were not exactly the interested robots: "
                   f"{few['updates_sent_to_others_than_the_interested']} of "
                   f"{few['updates']}: {verdict(ok)}")
    idle = results["idle"].get("total_percent")
    if idle is not None:
        out.append(f"Idle CPU under 1 % of a core per robot: {idle} %, {verdict(idle < 1)}")
    for m in results.get("memory", []):
        mean = (m.get("per_robot_mib") or {}).get("mean")
        if mean is not None:
            out.append(f"Memory: PSS per robot within 120 MiB at {m['robots']} robots "
                       f"({m['prestart']} pre-started launchers each): {mean} MiB, "
                       f"{verdict(mean <= 120)}")
    big = [s for s in results["scale"] if s["robots"] == 32]
    if big:
        out.append(f"32 robots complete the sample mission: {big[0]['verdict']} in "
                   f"{big[0]['wall_s']} s, {verdict(big[0]['completed'])}")
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    every = sub.add_parser("all")
    every.add_argument("--samples", type=int, default=300)
    every.add_argument("--team", type=int, nargs="*", default=[2, 4, 8])
    every.add_argument("--transitions", type=int, default=30)
    every.add_argument("--observed", type=int, default=10,
                       help="transitions, before the measured ones, during which the probe "
                       "also reads the team topic (message counts, READY stamps)")
    every.add_argument("--prestart", type=int, nargs="*", default=[0, 2],
                       help="pre-started launchers per robot to measure (0 = spawn)")
    every.add_argument("--pause", type=float, default=0.5,
                       help="seconds per robot between transitions, so that each decision "
                       "is measured on a settled team, not under the previous start-up")
    every.add_argument("--idle-seconds", type=float, default=30.0)
    every.add_argument("--scale", type=int, nargs="*", default=[2, 4, 8, 16, 32])
    every.add_argument("--scale-time-scale", type=float, default=20.0)
    every.add_argument("--scale-timeout", type=float, default=1500.0)
    every.add_argument("--memory", type=int, nargs="*", default=[3, 8])
    dec = sub.add_parser("decisions", help="the floor and the team with pre-started "
                         "launchers, latency and CPU per decision; updates the files")
    dec.add_argument("robots", type=int, nargs="*", default=[2, 4, 8])
    dec.add_argument("--prestart", type=int, default=2)
    dec.add_argument("--transitions", type=int, default=30)
    dec.add_argument("--observed", type=int, default=10)
    dec.add_argument("--pause", type=float, default=0.5)
    mem = sub.add_parser("memory", help="the memory scenarios alone; updates the files")
    mem.add_argument("robots", type=int, nargs="*", default=[3, 8])
    mem.add_argument("--prestart", type=int, nargs="+", default=list(MEMORY_PRESTARTS))
    mem.add_argument("--time-scale", type=float, default=5.0)
    mem.add_argument("--timeout", type=float, default=600.0)
    one = sub.add_parser("team", help="one team scenario, printed, no files written")
    one.add_argument("robots", type=int)
    one.add_argument("--prestart", type=int, default=0)
    one.add_argument("--transitions", type=int, default=30)
    one.add_argument("--observed", type=int, default=10,
                       help="transitions, before the measured ones, during which the probe "
                       "also reads the team topic (message counts, READY stamps)")
    one.add_argument("--pause", type=float, default=0.5)
    one_idle = sub.add_parser("idle", help="the idle scenario alone, printed")
    one_idle.add_argument("--seconds", type=float, default=30.0)
    floor = sub.add_parser("probe-floor")
    floor.add_argument("samples", type=int)
    one_exchange = sub.add_parser("exchange", help="the exchange floor alone, printed")
    one_exchange.add_argument("robots", type=int)
    one_exchange.add_argument("--count", type=int, default=30)
    one_exchange.add_argument("--rounds", action="store_true",
                              help="with the rest of the architecture's messages")
    one_exchange.add_argument("--cheapest", action="store_true",
                              help="READYs to one member, which sends COMMIT to all, and "
                                   "no publisher queues")
    exchange = sub.add_parser("probe-exchange")
    exchange.add_argument("robots", type=int)
    exchange.add_argument("count", type=int)
    exchange.add_argument("--rounds", action="store_true")
    exchange.add_argument("--cheapest", action="store_true")
    team = sub.add_parser("probe-team")
    team.add_argument("robots", type=int)
    team.add_argument("observed", type=int)
    team.add_argument("transitions", type=int)
    few = sub.add_parser("probe-few")
    few.add_argument("robots", type=int)
    few.add_argument("updates", type=int)
    one_few = sub.add_parser("few", help="the few-interested scenario alone; updates the files")
    one_few.add_argument("--robots", type=int, default=8)
    one_few.add_argument("--updates", type=int, default=20)
    one_few.add_argument("--pause", type=float, default=0.3)
    idle = sub.add_parser("probe-idle")
    idle.add_argument("seconds", type=float)
    sub.add_parser("echo")
    sub.add_parser("render", help="rewrite RESULTS.md from results.json")
    args = parser.parse_args()
    if args.command == "all":
        return main_all(args)
    if args.command == "memory":
        return main_memory(args)
    if args.command == "decisions":
        return main_decisions(args)
    if args.command == "team":
        print(json.dumps(run_team(args.robots, args.prestart, args.observed,
                                  args.transitions, args.pause), indent=1))
    elif args.command == "idle":
        print(json.dumps(run_idle(args.seconds), indent=1))
    elif args.command == "probe-floor":
        print(json.dumps(probe_floor(args.samples)))
    elif args.command == "exchange":
        scenario = Scenario("<launch/>", free_port())
        time.sleep(2.0)
        print(json.dumps(scenario.probe("probe-exchange", str(args.robots),
                                        str(args.count),
                                        *exchange_flags(args.rounds, args.cheapest)),
                         indent=1))
        scenario.close()
    elif args.command == "probe-exchange":
        print(json.dumps(probe_exchange(args.robots, args.count, args.rounds,
                                        args.cheapest)))
    elif args.command == "probe-few":
        print(json.dumps(probe_few(args.robots, args.updates)))
    elif args.command == "few":
        return main_few(args)
    elif args.command == "probe-team":
        print(json.dumps(probe_team(args.robots, args.observed, args.transitions)))
    elif args.command == "probe-idle":
        print(json.dumps(probe_idle(args.seconds)))
    elif args.command == "echo":
        return run_echo()
    elif args.command == "render":
        text = render(load_results())
        with open(RESULTS_MD, "w") as handle:
            handle.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
