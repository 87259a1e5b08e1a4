"""The message exchange of one team decision, and nothing else: a floor for decisions.

A decision of n robots needs, at the least, the fact that ends an entry reaching every
robot, every robot's READY reaching every other one (all to all, on one topic), and each
robot's call of its vote service. Here n peer processes and n vote services do exactly
that with rospy, on the team topic's message type and the Vote service, and no engine,
knowledge base, behaviours, events or logging at all. What the real team takes beyond
this figure is BITE's own work; this figure itself is what rospy on the machine costs.

bench.py calls probe() (in its `probe-exchange` process, on a private master), which
starts the peers and vote services as `exchange.py peer|vote` processes, sends the facts
one at a time, a pause apart, and returns the latencies: from the fact sent to the last
peer's vote answered.
"""
from __future__ import annotations

import os
import queue
import subprocess
import sys
import tempfile
import threading
import time
from typing import Dict, List

TOPIC = "/bench/exchange/team"


def _message(kind: str, sender: str, barrier: str, team: List[str]) -> object:
    """A team message of the size of a READY of the benchmark plan (three facts)."""
    from bite.msg import Fact, TeamMessage
    return TeamMessage(sender=sender, kind=kind, counter=1, barrier=barrier, team=team,
                       nodes=["b"], facts=[Fact(key=k, value="True", origin=sender, clock=1)
                                           for k in ("A", "B", "Finished")])


def run_vote(robot: str) -> int:
    import rospy
    from bite.srv import Vote, VoteResponse
    rospy.init_node("vote", anonymous=True)
    rospy.Service(f"/bench/exchange/{robot}/vote", Vote,
                  lambda req: VoteResponse(node=req.nodes[0], params=""))
    rospy.spin()
    return 0


def run_peer(robot: str, n: int, marks: str) -> int:
    """READY to all on each fact; when all READYs are in, vote; then mark the time."""
    import rospy
    from bite.msg import TeamMessage
    from bite.srv import Vote
    team = [f"robot{i}" for i in range(1, n + 1)]
    rospy.init_node("peer", anonymous=True)
    inbox: "queue.Queue[object]" = queue.Queue()
    pub = rospy.Publisher(TOPIC, TeamMessage, queue_size=1000)   # as bite.ros.channel
    rospy.Subscriber(TOPIC, TeamMessage, inbox.put, queue_size=1000, tcp_nodelay=True)
    name = f"/bench/exchange/{robot}/vote"
    rospy.wait_for_service(name)
    vote = rospy.ServiceProxy(name, Vote, persistent=True)
    readies: Dict[str, set] = {}
    decided: set = set()

    def decide(barrier: str) -> None:
        vote(["b"], team)
        line = f"{barrier} {robot} {time.time():.6f}\n"
        fd = os.open(marks, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, line.encode())
        finally:
            os.close(fd)

    while not rospy.is_shutdown():
        try:
            msg = inbox.get(timeout=0.5)
        except queue.Empty:
            continue
        if msg.sender == robot:
            continue
        barrier = msg.barrier
        if msg.kind == "FACT":
            pub.publish(_message("READY", robot, barrier, team))
            readies.setdefault(barrier, set()).add(robot)
        elif msg.kind == "READY":
            readies.setdefault(barrier, set()).add(msg.sender)
        if barrier not in decided and len(readies.get(barrier, ())) == n:
            decided.add(barrier)
            threading.Thread(target=decide, args=(barrier,), daemon=True).start()
    return 0


def probe(n: int, count: int, pause: float = 0.3) -> dict:
    import rospy
    from bite.msg import TeamMessage
    handle, marks = tempfile.mkstemp(prefix="bite-bench-exchange-", suffix=".txt")
    os.close(handle)
    me = os.path.abspath(__file__)
    procs = [subprocess.Popen([sys.executable, me, "vote", f"robot{i}"])
             for i in range(1, n + 1)]
    procs += [subprocess.Popen([sys.executable, me, "peer", f"robot{i}", str(n), marks])
              for i in range(1, n + 1)]
    try:
        rospy.init_node("bench_exchange")
        pub = rospy.Publisher(TOPIC, TeamMessage, queue_size=1000)
        deadline = time.time() + 120
        while pub.get_num_connections() < n and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(2.0)                      # the peers' own connections to each other
        sent: Dict[str, float] = {}
        for i in range(count + 2):
            barrier = str(i)
            sent[barrier] = time.time()
            pub.publish(_message("FACT", "driver", barrier, []))
            time.sleep(pause)
        time.sleep(1.0)
    finally:
        for proc in procs:
            proc.kill()
        for proc in procs:
            proc.wait()
    done: Dict[str, List[float]] = {}
    if os.path.exists(marks):
        with open(marks) as handle:
            for line in handle:
                barrier, _robot, stamp = line.split()
                done.setdefault(barrier, []).append(float(stamp))
        os.unlink(marks)
    lat = sorted(max(done[b]) - sent[b] for b in sent
                 if int(b) >= 2 and len(done.get(b, ())) == n)   # 0, 1: warm-up
    return {"robots": n, "samples": lat}


def main() -> int:
    command = sys.argv[1] if len(sys.argv) > 1 else ""
    if command == "vote":
        return run_vote(sys.argv[2])
    if command == "peer":
        return run_peer(sys.argv[2], int(sys.argv[3]), sys.argv[4])
    raise SystemExit(f"unknown command {command}")


if __name__ == "__main__":
    sys.exit(main())
