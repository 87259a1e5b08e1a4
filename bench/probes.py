"""The probes: each runs inside a scenario's private master as a process of its own
(`bench.py probe-...`), measures, and prints one JSON object."""
from __future__ import annotations

import os
import statistics
import subprocess
import sys
import threading
import time
from typing import Dict, List, Tuple

from common import (BENCH, BusySampler, HERE, MARKS_VARIABLE, ROOT, lowest_priority,
                    proc_cpu, robot_pids, summary)


def probe_floor(samples: int) -> dict:
    """Ping-pong through an echo process on the same master: one hop = RTT / 2."""
    import rospy
    from std_msgs.msg import Float64
    echo = subprocess.Popen([sys.executable, BENCH, "echo"])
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

def probe_exchange(n: int, count: int, rounds: bool = False,
                   cheapest: bool = False, kb_process: bool = False,
                   work: str = "", transport: str = "topic") -> dict:
    """The decision's message exchange alone (bench/exchange.py) for n robots; with
    `rounds`, the messages of the rest of the architecture too (`kb_process`: with the
    knowledge base a process of its own, not in the main node's); `cheapest`: with the
    cheapest barrier (READYs to one member, its COMMIT to all) instead of BITE's, and
    every message written without a queue; `work`: what each peer's receiving thread
    also does with each team message (exchange.per_message_work); `transport` udp: the
    team's messages as datagrams."""
    sys.path.insert(0, HERE)
    import exchange
    sampler = BusySampler.of_this_scenario()
    got = exchange.probe(n, count, rounds=rounds, cheapest=cheapest, kb_process=kb_process,
                         work=work, transport=transport)
    sampler.stop()
    return {"robots": n, "rounds": rounds, "cheapest": cheapest,
            **({"transport": transport} if transport != "topic" else {}),
            **({"kb_process": True} if kb_process else {}),
            **({"work": work} if work else {}),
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
    from bite.plan.model import load_plan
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
