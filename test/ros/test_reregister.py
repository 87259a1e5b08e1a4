"""A robot's processes register again with a new master when its main node says so
(bite.ros.link.reregister): the knowledge base and the behaviour processes follow the main
node's `bite/masters` count instead of each asking the master once a second."""
import pathlib
import xmlrpc.client

import pytest
from std_msgs.msg import UInt32

from bite.ros.link import reregister
from rosprocs import HelperNodes, wait_until

NODES = str(pathlib.Path(__file__).with_name("follower_nodes.py"))
FOLLOWER = "/robot1/follower"


class Nodes(HelperNodes):
    """A roscore of the test's own, and the main node and a follower in /robot1."""

    def __init__(self, tmp_path, port):
        super().__init__(NODES, tmp_path, port, "/test_reregister", ROS_NAMESPACE="/robot1")
        self.start("main")
        self.start("follower")

    def knows(self, node):
        code, _message, _uri = xmlrpc.client.ServerProxy(self.uri).lookupNode("/test", node)
        return code == 1

    def subscribers(self, topic):
        return next((nodes for name, nodes in self.state()[1] if name == topic), [])


@pytest.fixture
def nodes(tmp_path, free_port):
    with Nodes(tmp_path, free_port) as made:
        yield made


def test_a_follower_registers_again_when_the_main_node_counts_a_new_master(nodes):
    assert wait_until(lambda: "ready" in nodes.said("follower") and
                      FOLLOWER in nodes.subscribers("/robot1/bite/masters"), 30), \
        nodes.said("follower")
    # the latched first count has reached the follower, which registered with this master
    assert wait_until(lambda: "heard 1" in nodes.said("follower"), 10), nodes.said("follower")
    nodes.restart_master()
    # The follower does not ask the new master by itself: two of the old once-a-second
    # questions would have found it by now. (A wait for something that must not happen.)
    assert not wait_until(lambda: nodes.knows(FOLLOWER), 2.5)
    nodes.tell("main", "2")
    assert wait_until(lambda: nodes.knows(FOLLOWER), 15), nodes.said("follower")
    assert wait_until(lambda: FOLLOWER in nodes.subscribers("/robot1/bite/masters"), 5)
    assert "registered" in nodes.said("follower")


class Recorder:
    """rospy.Subscriber's stand-in that keeps the callback."""

    def __init__(self, topic, msg_type, callback, queue_size):
        self.topic, self.callback = topic, callback


@pytest.mark.parametrize("counts, asks", [
    ([1], 0),                # the master the main node started with: nothing to do
    ([1, 1], 0),             # a count heard again (a second connection): nothing
    ([1, 2], 1),             # a new master
    ([1, 2, 2, 3], 2),
    ([3], 1),                # a master came before this process connected: ask once
    ([1, 2, 1], 2),          # the main node was respawned: ask once, the master knows us
])
def test_which_counts_make_a_follower_ask(monkeypatch, counts, asks):
    asked = []
    monkeypatch.setattr(reregister.rospy, "Subscriber", Recorder)
    monkeypatch.setattr(reregister, "_register_until_known", asked.append)
    follower = reregister.follow_main_node("robot1")
    for count in counts:
        follower.callback(UInt32(data=count))
    assert len(asked) == asks
