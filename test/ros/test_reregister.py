"""A robot's processes register again with a new master when its main node says so
(bite.ros.reregister): the knowledge base and the behaviour processes follow the main
node's `bite/masters` count instead of each asking the master once a second."""
import os
import pathlib
import subprocess
import sys
import xmlrpc.client

import pytest
from std_msgs.msg import UInt32

from bite.ros import reregister
from rosprocs import kill_group, kill_master, start_roscore, wait_until

NODES = str(pathlib.Path(__file__).with_name("follower_nodes.py"))
FOLLOWER = "/robot1/follower"


class Nodes:
    """A roscore of the test's own, and the main node and a follower in /robot1."""

    def __init__(self, tmp_path, port):
        self.port, self.home = port, tmp_path
        self.uri = f"http://127.0.0.1:{port}"
        self.env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_HOME=str(tmp_path),
                        ROS_NAMESPACE="/robot1")
        self.core = start_roscore(port, self.env, "/test_reregister")
        self.outputs = {}
        self.main = self._start("main", stdin=subprocess.PIPE)
        self.follower = self._start("follower")

    def _start(self, role, **kwargs):
        self.outputs[role] = self.home / f"{role}.out"
        return subprocess.Popen([sys.executable, NODES, role], env=self.env,
                                stdout=open(self.outputs[role], "w"),
                                stderr=subprocess.STDOUT, text=True, start_new_session=True,
                                **kwargs)

    def said(self, role):
        return self.outputs[role].read_text()

    def knows(self, node):
        code, _message, _uri = xmlrpc.client.ServerProxy(self.uri).lookupNode("/test", node)
        return code == 1

    def subscribers(self, topic):
        _code, _message, state = xmlrpc.client.ServerProxy(self.uri).getSystemState("/test")
        return next((nodes for name, nodes in state[1] if name == topic), [])

    def close(self):
        for process in (self.main, self.follower):
            kill_group(process)
        kill_master(self.core, self.port, self.home)


@pytest.fixture
def nodes(tmp_path, free_port):
    made = Nodes(tmp_path, free_port)
    try:
        yield made
    finally:
        made.close()


def test_a_follower_registers_again_when_the_main_node_counts_a_new_master(nodes):
    assert wait_until(lambda: "ready" in nodes.said("follower") and
                      FOLLOWER in nodes.subscribers("/robot1/bite/masters"), 30), \
        nodes.said("follower")
    # the latched first count has reached the follower, which registered with this master
    assert wait_until(lambda: "heard 1" in nodes.said("follower"), 10), nodes.said("follower")
    kill_master(nodes.core, nodes.port, nodes.home)
    nodes.core = start_roscore(nodes.port, nodes.env, "/test_reregister")
    # The follower does not ask the new master by itself: two of the old once-a-second
    # questions would have found it by now. (A wait for something that must not happen.)
    assert not wait_until(lambda: nodes.knows(FOLLOWER), 2.5)
    nodes.main.stdin.write("2\n")
    nodes.main.stdin.flush()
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
