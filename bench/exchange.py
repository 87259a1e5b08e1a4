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

With `rounds` (probe(..., rounds=True)) each robot also has the other parts a robot of
the architecture has, and each does the least a decision asks of it: the peer passes the
fact to its knowledge base, tells the running behaviour process to stop, and after the
vote publishes the DECISION event (read by the probe, as the real benchmark reads them),
assigns the next entry to a second behaviour process, which attaches to the knowledge
base (the Attach service), and hands its new stack to the knowledge base. The knowledge
base is in the peer's process, as robot.launch has it (BITE.py's `~serve_knowledge`):
the fact and the stack are handed over by call, which costs nothing here, and the peer
serves Attach. With `kb_process` it is a process of its own (KnowledgeBase.py's node, as
robot.launch with knowledge:=false and the original's launch files have it), reached on
the robot's topics. This is the floor of the whole architecture: the figure any
implementation of it with rospy on the machine pays, before it does any work of its own.

The robot's own topics are written without a queue, straight from the sending thread,
as bite.ros.link.writer writes them; the team topic keeps rospy's queued publisher, as
bite.ros.link.channel does (a thread per subscriber, so that no stalled teammate holds up the
rest).

With `cheapest`, the figure is the lowest any implementation of the architecture could
reach with rospy on the machine: the cheapest barrier there is instead of all to all
(every robot sends its READY to one member, robot1, on a topic of that member's own, and
robot1, holding them all, sends one COMMIT on the team topic, which lets every robot
vote: about 2(n-1) receptions instead of n(n-1), for one more hop), and every message,
the team's too, written without a queue. BITE does neither: its READYs go on the one
team topic (the design's team channel, which a recording of /bite/team holds whole),
and a team message is never written by a thread that a stalled teammate could block.
"""
from __future__ import annotations

import os
import queue
import subprocess
import sys
import tempfile
import threading
import time
import warnings
from typing import Callable, Dict, List, Optional

TOPIC = "/bench/exchange/team"
EVENTS = "/bench/exchange/events"
TEAM_QUEUE = 1000            # bite.ros.link.channel's queue_size for the team topic

# rospy warns about each publisher made without a queue (see bite.ros.link.writer)
warnings.filterwarnings("ignore", message="The publisher should be created with an "
                        "explicit keyword argument 'queue_size'", category=SyntaxWarning)


def _robots(n: int) -> List[str]:
    return [f"robot{i}" for i in range(1, n + 1)]


def _robot_topic(robot: str, name: str) -> str:
    return f"/bench/exchange/{robot}/{name}"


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
    rospy.Service(_robot_topic(robot, "vote"), Vote,
                  lambda req: VoteResponse(node=req.nodes[0], params=""))
    rospy.spin()
    return 0


def run_kb(robot: str) -> int:
    """The knowledge base stand-in: takes the relayed facts and stacks, serves Attach."""
    import rospy
    from bite.msg import Status, TeamMessage
    from bite.srv import Attach, AttachResponse
    rospy.init_node("kb", anonymous=True)
    rospy.Subscriber(_robot_topic(robot, "kb_team"), TeamMessage, lambda m: None,
                     queue_size=1000, tcp_nodelay=True)
    rospy.Subscriber(_robot_topic(robot, "stack"), Status, lambda m: None,
                     queue_size=10, tcp_nodelay=True)
    rospy.Service(_robot_topic(robot, "attach"), Attach, lambda req: AttachResponse())
    rospy.spin()
    return 0


def run_behavior(robot: str, index: str) -> int:
    """A behaviour process stand-in: stops on "stop", attaches on "assign"."""
    import rospy
    from std_msgs.msg import String
    from bite.srv import Attach
    rospy.init_node("behavior", anonymous=True)
    name = _robot_topic(robot, "attach")
    rospy.wait_for_service(name)
    attach = rospy.ServiceProxy(name, Attach, persistent=True)
    attach("")                                       # connected before it is assigned
    rospy.Subscriber(_robot_topic(robot, f"control{index}"), String,
                     lambda m: attach("entry") if m.data == "assign" else None,
                     queue_size=10, tcp_nodelay=True)
    rospy.spin()
    return 0


class _Rounds:
    """A peer's part of the architecture floor: what it tells its other processes."""

    def __init__(self, robot: str, kb_process: bool) -> None:
        import rospy
        from bite.msg import Event, Status, TeamMessage
        from bite.srv import Attach, AttachResponse
        from std_msgs.msg import String
        self._now = rospy.Time.now
        self._event, self._status, self._string = Event, Status, String
        self.robot = robot
        # written without a queue, as bite.ros.link.writer writes a robot's own topics
        self.kb = self.stack = None
        if kb_process:
            self.kb = rospy.Publisher(_robot_topic(robot, "kb_team"), TeamMessage,
                                      queue_size=None)
            self.stack = rospy.Publisher(_robot_topic(robot, "stack"), Status,
                                         queue_size=None, latch=True)
        else:
            rospy.Service(_robot_topic(robot, "attach"), Attach, lambda req: AttachResponse())
        self.controls = [rospy.Publisher(_robot_topic(robot, f"control{i}"), String,
                                         queue_size=None, latch=True) for i in (0, 1)]
        self.events = rospy.Publisher(EVENTS, Event, queue_size=None)
        self.count = 0

    def on_fact(self, msg: object) -> None:
        if self.kb is not None:
            self.kb.publish(msg)
        self.controls[self.count % 2].publish(self._string(data="stop"))

    def on_decided(self, team: List[str]) -> None:
        self.events.publish(self._event(stamp=self._now(), robot=self.robot,
                                        kind="DECISION", node="b", behavior="Toggler",
                                        team=team, params="", entry="e", detail="next:e",
                                        barrier="next:e"))
        self.count += 1
        self.controls[self.count % 2].publish(self._string(data="assign"))
        if self.stack is not None:
            self.stack.publish(self._status(stamp=self._now(), robot=self.robot,
                                            phase="MONITORING"))


def per_message_work(work: str, robot: str, n: int) -> Optional[Callable[[object], None]]:
    """What `work` (bench.py exchange --work) has `robot`'s peer do with each team message
    in the thread that receives it, before it queues it: `convert`, what BITE.py's
    receiving thread does (bite.ros.link.channel: its own message, which rospy hands back,
    left at once; any other made the core's message and checked, so that a malformed or
    foreign one would be counted and dropped); `spin:US`, US microseconds
    of this thread's own CPU in a loop, a cost known alone whatever the load; empty,
    nothing (the floor)."""
    if not work:
        return None
    if work == "convert":
        from bite.ros.convert import team_from_ros
        from bite.team.validate import refusal
        team = frozenset(_robots(n)) | {"driver"}

        def convert(msg: object) -> None:
            if msg.sender == robot:  # type: ignore[attr-defined]
                return
            cause = refusal(team_from_ros(msg), team)
            if cause is not None:   # the floor's messages are BITE's shape: never, or a bug
                print(f"bench/exchange: BITE's checks refuse a floor {msg.kind} "  # type: ignore[attr-defined]
                      f"({cause})", file=sys.stderr, flush=True)
        return convert
    if work.startswith("spin:"):
        seconds = float(work[len("spin:"):]) / 1e6

        def spin(_msg: object) -> None:
            end = time.thread_time() + seconds
            while time.thread_time() < end:
                pass
        return spin
    raise SystemExit(f"unknown --work {work!r}: convert or spin:MICROSECONDS")


class _Datagrams:
    """The floor's team channel over UDP (bench.py decisions --transport udp): each
    peer's socket, read by the peer's own loop (the least any implementation pays: no
    thread hands a datagram on), and each message sent to each other peer as one
    datagram in bite.team.datagrams' frame, as BITE.py sends it."""

    def __init__(self, robot: str, ports: Dict[str, int]) -> None:
        import socket
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", ports[robot]))
        self.others = [("127.0.0.1", p) for r, p in sorted(ports.items()) if r != robot]
        self.number = 0

    def publish(self, msg: object) -> None:
        for part in _datagrams_of(msg, self.number):
            for address in self.others:
                self.sock.sendto(part, address)
        self.number += 1

    def receive(self, timeout: float) -> Optional[object]:
        import select
        from bite.msg import TeamMessage
        from bite.team.datagrams import HEADER
        if not select.select([self.sock], [], [], timeout)[0]:
            return None
        frame = self.sock.recv(65535)
        msg = TeamMessage()
        msg.deserialize(frame[HEADER.size:])   # the floor's messages fit one frame
        return msg


def _datagrams_of(msg: object, number: int) -> List[bytes]:
    import io
    from bite.team.datagrams import frames
    buffer = io.BytesIO()
    msg.serialize(buffer)  # type: ignore[attr-defined]
    return frames(number, buffer.getvalue())


def _ports_argument(text: str) -> Dict[str, int]:
    """`robot1=7001,robot2=7002` (or `-`: the team topic)."""
    if text == "-":
        return {}
    return {name: int(port) for name, port in (item.split("=") for item in text.split(","))}


def run_peer(robot: str, n: int, marks: str, rounds: bool = False,
             cheapest: bool = False, kb_process: bool = False, work: str = "",
             ports: Optional[Dict[str, int]] = None) -> int:
    """READY to all on each fact; when all READYs are in, vote; then mark the time.
    With `rounds`, also the rest of a decision's messages to the robot's own processes.
    With `cheapest`, READY to robot1 only, which sends COMMIT to all once it has all, and
    no queue for the team's messages either. With `work`, each team message also costs
    the receiving thread that work (per_message_work): what a known piece of BITE's
    per-message work costs a decision in place. With `ports` (every robot's UDP port)
    the team's messages go as datagrams (_Datagrams), not on the team topic."""
    import rospy
    from bite.msg import TeamMessage
    from bite.srv import Vote
    team = _robots(n)
    rospy.init_node("peer", anonymous=True)
    inbox: "queue.Queue[object]" = queue.Queue()
    team_queue: Optional[int] = None if cheapest else TEAM_QUEUE
    pub = rospy.Publisher(TOPIC, TeamMessage, queue_size=team_queue)

    extra_work = per_message_work(work, robot, n)

    def take(msg: object) -> None:
        if extra_work is not None:
            extra_work(msg)
        inbox.put(msg)

    udp = _Datagrams(robot, ports) if ports else None
    if udp is None:
        rospy.Subscriber(TOPIC, TeamMessage, take, queue_size=1000, tcp_nodelay=True)
    else:
        pub = udp  # type: ignore[assignment]
    name = _robot_topic(robot, "vote")
    rospy.wait_for_service(name)
    vote = rospy.ServiceProxy(name, Vote, persistent=True)
    extra = _Rounds(robot, kb_process) if rounds else None
    readies: Dict[str, set] = {}
    decided: set = set()
    leader = team[0] if cheapest else ""
    ready_pub = pub
    if robot == leader:
        rospy.Subscriber(_robot_topic(leader, "inbox"), TeamMessage, inbox.put,
                         queue_size=1000, tcp_nodelay=True)
    elif leader:
        ready_pub = rospy.Publisher(_robot_topic(leader, "inbox"), TeamMessage,
                                    queue_size=team_queue)

    def decide(barrier: str) -> None:
        vote(["b"], team)
        line = f"{barrier} {robot} {time.time():.6f}\n"
        fd = os.open(marks, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, line.encode())
        finally:
            os.close(fd)
        if extra is not None:
            extra.on_decided(team)

    if udp is not None:
        rospy.set_param(f"/bench/exchange/ready/{robot}", True)
    while not rospy.is_shutdown():
        if udp is not None:
            msg = udp.receive(0.5)
            if msg is None:
                continue
        else:
            try:
                msg = inbox.get(timeout=0.5)
            except queue.Empty:
                continue
        if msg.sender == robot:
            continue
        barrier = msg.barrier
        if msg.kind == "FACT":
            if robot != leader:
                ready_pub.publish(_message("READY", robot, barrier, team))
            readies.setdefault(barrier, set()).add(robot)
            if extra is not None:
                extra.on_fact(msg)
        elif msg.kind == "READY":
            readies.setdefault(barrier, set()).add(msg.sender)
        elif msg.kind == "COMMIT":
            readies[barrier] = set(team)
        if barrier not in decided and len(readies.get(barrier, ())) == n:
            decided.add(barrier)
            if robot == leader:
                pub.publish(_message("COMMIT", robot, barrier, team))
            threading.Thread(target=decide, args=(barrier,), daemon=True).start()
    return 0


def _free_udp_ports(robots: List[str]) -> Dict[str, int]:
    import socket
    held = []
    for _robot in robots:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sock.bind(("127.0.0.1", 0))
        held.append(sock)
    ports = {r: s.getsockname()[1] for r, s in zip(robots, held)}
    for sock in held:
        sock.close()
    return ports


def probe(n: int, count: int, pause: float = 0.3, rounds: bool = False,
          cheapest: bool = False, kb_process: bool = False, work: str = "",
          transport: str = "topic") -> dict:
    """`transport` udp: the team's messages as datagrams (not with `cheapest`)."""
    import socket
    import rospy
    from bite.msg import Event, TeamMessage
    if transport == "udp" and cheapest:
        raise SystemExit("bench/exchange: --cheapest is a floor of the team topic only")
    handle, marks = tempfile.mkstemp(prefix="bite-bench-exchange-", suffix=".txt")
    os.close(handle)
    me = os.path.abspath(__file__)
    robots = _robots(n)
    commands = [["vote", r] for r in robots]
    if rounds:
        commands += [["kb", r] for r in robots if kb_process]
        commands += [["behavior", r, str(i)] for r in robots for i in (0, 1)]
    ports = _free_udp_ports(robots) if transport == "udp" else {}
    ports_text = ",".join(f"{r}={p}" for r, p in ports.items()) or "-"
    commands += [["peer", r, str(n), marks, "rounds" if rounds else "-",
                  "cheapest" if cheapest else "-", "kb" if kb_process else "-", work or "-",
                  ports_text]
                 for r in robots]
    procs = [subprocess.Popen([sys.executable, me] + c) for c in commands]
    try:
        rospy.init_node("bench_exchange")
        pub = rospy.Publisher(TOPIC, TeamMessage, queue_size=1000)
        events = rospy.Subscriber(EVENTS, Event, lambda m: None, queue_size=1000) \
            if rounds else None
        deadline = time.time() + 120

        def connected() -> bool:
            if ports:
                ready = rospy.get_param("/bench/exchange/ready", {})
                return all(ready.get(r) for r in robots)
            return pub.get_num_connections() >= n

        while time.time() < deadline and (not connected() or (
                events is not None and events.get_num_connections() < n)):
            time.sleep(0.05)
        time.sleep(2.0)                      # the peers' own connections to each other
        sent: Dict[str, float] = {}
        driver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for i in range(count + 2):
            barrier = f"round:{i}"          # a BITE barrier's shape, kind:subject
            sent[barrier] = time.time()
            fact = _message("FACT", "driver", barrier, [])
            if ports:
                for part in _datagrams_of(fact, i):
                    for port in ports.values():
                        driver.sendto(part, ("127.0.0.1", port))
            else:
                pub.publish(fact)
            time.sleep(pause)
        driver.close()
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
    measured = [b for b in list(sent)[2:] if len(done.get(b, ())) == n]  # the first 2: warm-up
    return {"robots": n, "samples": sorted(max(done[b]) - sent[b] for b in measured),
            "windows": [(sent[b], max(done[b])) for b in measured]}


def main() -> int:
    command = sys.argv[1] if len(sys.argv) > 1 else ""
    if command == "vote":
        return run_vote(sys.argv[2])
    if command == "peer":
        return run_peer(sys.argv[2], int(sys.argv[3]), sys.argv[4],
                        sys.argv[5] == "rounds", sys.argv[6] == "cheapest",
                        sys.argv[7] == "kb",
                        "" if sys.argv[8] == "-" else sys.argv[8],
                        _ports_argument(sys.argv[9]))
    if command == "kb":
        return run_kb(sys.argv[2])
    if command == "behavior":
        return run_behavior(sys.argv[2], sys.argv[3])
    raise SystemExit(f"unknown command {command}")


if __name__ == "__main__":
    sys.exit(main())
