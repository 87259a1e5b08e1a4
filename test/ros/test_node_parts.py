"""Parts of the ROS nodes that need rospy and roslaunch but no master."""
import time

import roslaunch.pmon

from bite.team.messages import TeamMsg

from bite.ros.process import slow_process_monitor


def test_the_process_monitor_sleeps_the_slower_period_and_keeps_its_clock():
    slow_process_monitor.slow_down()
    slow_process_monitor.slow_down()            # a second spawner in one process
    began = time.monotonic()
    roslaunch.pmon.time.sleep(0.1)              # what its loop asks for each round
    assert time.monotonic() - began >= slow_process_monitor.PERIOD * 0.95
    assert abs(roslaunch.pmon.time.time() - time.time()) < 1.0
    began = time.monotonic()
    time.sleep(0.01)                            # the rest of the process is untouched
    assert time.monotonic() - began < slow_process_monitor.PERIOD


class _NoTopic:
    """rospy's Publisher and Subscriber, with no master to register with."""

    def __init__(self, *args, **kwargs):
        pass


def test_the_main_node_leaves_other_robots_knowledge_unread(monkeypatch):
    """At 32 robots most of the team topic is knowledge bases' ACKs and DIGESTs to other
    robots: they reach no handler (and are not counted as drops), while this robot's
    knowledge, and every main node's message, do."""
    import rospy
    from bite.msg import TeamMessage

    from bite.team.messages import Counters
    from bite.ros.link.channel import TeamChannel
    monkeypatch.setattr(rospy, "Publisher", _NoTopic)
    monkeypatch.setattr(rospy, "Subscriber", _NoTopic)
    handled = []
    counters = Counters()
    channel = TeamChannel("r1", ("r1", "r2", "r3"), "/bite/team", handled.append, counters)
    for kind in ("ACK", "DIGEST", "NACK", "FACT"):
        channel._receive(TeamMessage(sender="r2", kind=kind, recipients=["r3"], seqs=[1],
                                     incarnations=[1] if kind == "ACK" else []))
    assert handled == [] and not counters.dropped
    channel._receive(TeamMessage(sender="r2", kind="ACK", recipients=["r1"], seqs=[1],
                                 incarnations=[1]))
    channel._receive(TeamMessage(sender="r3", kind="HEARTBEAT"))
    assert [m.kind for m in handled] == ["ACK", "HEARTBEAT"]


def test_what_arrived_is_taken_in_before_a_tick_in_order_within_a_budget():
    """Heartbeats that waited in the main loop's queue behind a slow item are handed to
    the engine before it judges silence; a queue that never empties does not hold the
    tick back for longer than the budget."""
    import queue

    from bite.ros.nodes.bite_node import drain
    items: "queue.Queue" = queue.Queue()
    for n in range(5):
        items.put(("msg", n))
    handed = []
    assert drain(items, handed.append, budget=5.0) == 5
    assert [n for _, n in handed] == [0, 1, 2, 3, 4] and items.empty()
    assert drain(items, handed.append, budget=5.0) == 0, "an empty queue: at once"

    def refill(item):
        items.put(item)                  # every item handled brings another
        time.sleep(0.01)
    items.put(("msg", 0))
    count = drain(items, refill, budget=0.2)
    assert 1 <= count < 100, "it stopped at the budget, not when the queue emptied"


def test_a_knowledge_base_in_the_main_nodes_process_is_handed_what_it_needs_by_call(
        monkeypatch):
    """robot.launch's BITE.py keeps the knowledge base in its process: the relay hands it
    this robot's knowledge and each teammate's changed stack by call, on no topic, and
    leaves it the READYs (and a stack it already has) as it does on the topic."""
    import rospy

    from bite.ros.link.writer import Writer
    from bite.ros.nodes.kb_handover import KnowledgeHandover
    made = []
    monkeypatch.setattr(rospy, "Publisher", lambda *a, **k: made.append(a) or _NoTopic())
    taken = []
    relay = KnowledgeHandover(Writer(), "r1", local=taken.append)
    fact = TeamMsg(sender="r2", kind="FACT", recipients=("r1",))
    other = TeamMsg(sender="r2", kind="FACT", recipients=("r3",))
    beat = TeamMsg(sender="r2", kind="HEARTBEAT", stack=("a",))
    ready = TeamMsg(sender="r2", kind="READY", barrier="next:e1")
    for msg in (fact, other, beat, beat, ready):
        relay.offer(msg)
    assert taken == [fact, beat] and made == [] and relay.connected()


def test_a_teammates_stack_offered_before_the_knowledge_base_connected_is_passed_on_once_it_has():
    """KnowledgeBase.py as a node of its own: what the main node passes on before that
    node has connected is lost, so the stack it carried must be passed on again with the
    teammate's next heartbeat (not only at its next change: the knowledge base would
    route this robot's first fact to nobody)."""
    from bite.ros.nodes.kb_handover import KnowledgeHandover

    class Publication:
        def __init__(self) -> None:
            self.connections, self.sent = 0, []

        def get_num_connections(self) -> int:
            return self.connections

        def publish(self, msg) -> None:
            if self.connections:         # with none, rospy's publish reaches nobody
                self.sent.append(msg)

    class Writer:
        def publisher(self, topic, kind):
            self.made = Publication()
            return self.made

    writer = Writer()
    handover = KnowledgeHandover(writer, "r1")
    beat = TeamMsg(sender="r2", kind="HEARTBEAT", stack=("a",))
    handover.offer(beat)                 # the knowledge base's node is not there yet
    writer.made.connections = 1
    handover.offer(beat)                 # the same stack, heartbeats later
    handover.offer(beat)
    assert [m.stack for m in writer.made.sent] == [["a"]], \
        "passed on once it could be heard, and then not again for the same stack"


def test_a_knowledge_base_asks_again_for_a_missing_version_at_once_not_at_its_next_tick(
        monkeypatch):
    """The knowledge base in BITE.py's process sleeps to its next deadline, and is woken
    only when a message makes that deadline earlier. A FACT that shows a gap (sequence 2
    of a teammate, 1 never came) must bring its NACK within the core's short delay, not
    at the thread's next regular look (2 s here: the counters; the digest is 30 s)."""
    import threading

    import rospy

    from bite.knowledge.base import KbConfig
    from bite.knowledge.facts import Fact
    from bite.plan.model import load_plan
    from bite.ros.nodes import kb_node
    from bite.ros import settings as robot_settings
    sent = []
    nacked = threading.Event()

    class _Topic(_NoTopic):
        def publish(self, msg):
            sent.append(msg)
            if getattr(msg, "kind", "") == "NACK":
                nacked.set()

        def get_num_connections(self):
            return 1

    for name in ("Publisher", "Subscriber", "Service"):
        monkeypatch.setattr(rospy, name, _Topic)
    monkeypatch.setattr(kb_node, "KbConfig", lambda: KbConfig(digest_period=30.0))
    monkeypatch.setattr(rospy.rostime, "_rostime_initialized", True)   # wall time, no node
    made = robot_settings.read_settings(["bite", "r1", "r1,r2"], "BITE.py", need_team=True,
                                        param=robot_settings.Parameters({}, {}))
    plan_file, deps_file = robot_settings.plan_paths(made)
    node = kb_node.KnowledgeBaseNode(made, load_plan(plan_file, deps_file),
                                     to_engine=lambda facts: None)
    thread = node.start_thread()
    try:
        deadline = time.time() + 5.0
        while node._wait_until <= time.time() and time.time() < deadline:
            time.sleep(0.005)               # its first look done: it sleeps to a deadline
        assert node._wait_until > time.time() + 0.5, "it sleeps to its next deadline"
        node.take_team(TeamMsg(sender="r2", kind="FACT", recipients=("r1",), seqs=(2,),
                               incarnation=1, facts=(Fact(1, "r2", "Seen", "True"),)))
        assert nacked.wait(1.0), "no NACK within 1 s of the gap"
        nack = [m for m in sent if getattr(m, "kind", "") == "NACK"][0]
        assert (nack.recipients, list(nack.seqs)) == (["r2"], [1])
    finally:
        node.halted_at = time.time() - kb_node.LINGER - 1.0
        node.wake.set()
        thread.join(2.0)
