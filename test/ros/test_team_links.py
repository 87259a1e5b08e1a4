"""A main node connects again to the team publishers rospy lost or never heard of
(bite.ros.link.team_links): a publisherUpdate from the master that never arrived, a
connection its publisher closed, and one rospy gave up. Without it, rospy hears none of
those publishers again."""
import pathlib

import pytest

from rosprocs import HelperNodes, wait_until

NODES = str(pathlib.Path(__file__).with_name("team_link_nodes.py"))
TOPIC = "/team_links_test"


class Nodes(HelperNodes):
    """A roscore of the test's own, a talker and a listener on TOPIC."""

    def __init__(self, tmp_path, port):
        super().__init__(NODES, tmp_path, port, "/test_team_links")

    def start(self, role, *args):
        process = super().start(role, *args)
        assert wait_until(lambda: "ready" in self.said(role), 30), self.said(role)
        return process

    def publishers(self):
        return next((nodes for name, nodes in self.state()[0] if name == TOPIC), [])

    def drop(self):
        """The talker closes its connections; the count it had then."""
        self.tell("talker", "drop")
        assert wait_until(lambda: "dropped at" in self.said("talker"), 10)
        return int(self.said("talker").split("dropped at ")[1].split()[0])

    def heard_after(self, count):
        """Whether the listener heard a count published after `count`."""
        return any(int(line.split()[1]) > count for line in self.said("listener").splitlines()
                   if line.startswith("got "))


@pytest.fixture
def nodes(tmp_path, free_port):
    with Nodes(tmp_path, free_port) as made:
        yield made


def _talker_after_the_listener(nodes, *args):
    nodes.start("listener", *args)
    nodes.start("talker")
    assert wait_until(lambda: "/talker" in nodes.publishers() and
                      "lost an update" in nodes.said("listener"), 15), nodes.said("listener")


def test_without_mending_a_lost_update_from_the_master_leaves_the_publisher_unheard(nodes):
    _talker_after_the_listener(nodes)
    # a wait for something that must not happen: rospy does not ask again by itself
    assert not wait_until(lambda: "heard" in nodes.said("listener"), 3), \
        nodes.said("listener")


def test_a_listener_that_lost_the_masters_update_asks_and_hears_the_publisher(nodes):
    _talker_after_the_listener(nodes, "--mend")
    assert wait_until(lambda: "heard" in nodes.said("listener"), 20), nodes.said("listener")
    assert "mended 1" in nodes.said("listener")


def test_without_mending_a_connection_the_publisher_closed_stays_closed(nodes):
    nodes.start("talker")
    nodes.start("listener")
    assert wait_until(lambda: "heard" in nodes.said("listener"), 15), nodes.said("listener")
    dropped = nodes.drop()
    assert not wait_until(lambda: nodes.heard_after(dropped + 10), 3), nodes.said("listener")


def test_a_connection_the_publisher_closed_is_made_again(nodes):
    nodes.start("talker")
    nodes.start("listener", "--mend")
    assert wait_until(lambda: "heard" in nodes.said("listener"), 15), nodes.said("listener")
    dropped = nodes.drop()
    assert wait_until(lambda: nodes.heard_after(dropped + 10), 20), nodes.said("listener")
    assert "mended 1" in nodes.said("listener")


def test_without_mending_a_connection_rospy_gave_up_is_never_made(nodes):
    nodes.start("talker")
    nodes.start("listener", "--give-up")
    assert not wait_until(lambda: "heard" in nodes.said("listener"), 3), \
        nodes.said("listener")


def test_a_connection_rospy_gave_up_is_made_again(nodes):
    nodes.start("talker")
    nodes.start("listener", "--give-up", "--mend")
    assert wait_until(lambda: "heard" in nodes.said("listener"), 20), nodes.said("listener")
    assert "mended 1" in nodes.said("listener")


class _Connection:
    def __init__(self, endpoint_id, done=False):
        self.endpoint_id, self.done = endpoint_id, done


class _Impl:
    """rospy's subscriber impl, as far as connect_missing looks at it."""

    def __init__(self, *connections):
        self.connections = list(connections)

    def has_connection(self, endpoint_id):
        return any(c.endpoint_id == endpoint_id for c in self.connections)

    def remove_connection(self, connection):
        self.connections.remove(connection)


@pytest.fixture
def master_lists(monkeypatch):
    """connect_missing's master answers publishers A and B; what it handed over."""
    from bite.ros.link import team_links
    class Master:
        def registerSubscriber(self, *args):
            return 1, "", ["http://a:1/", "http://b:1/"]

    handed = []

    class Node:
        def __init__(self, uri):
            pass

        def publisherUpdate(self, caller, topic, publishers):
            handed.append(publishers)
    impl = _Impl(_Connection("http://a:1/"), _Connection("http://b:1/", done=True))
    monkeypatch.setattr(team_links, "master_proxy", Master)
    monkeypatch.setattr(team_links.xmlrpc.client, "ServerProxy", Node)
    monkeypatch.setattr(team_links, "get_topic_manager",
                        lambda: type("TM", (), {"get_subscriber_impl": lambda s, t: impl})())
    monkeypatch.setattr(team_links.rospy, "get_name", lambda: "/robot1/bite")
    monkeypatch.setattr(team_links.rospy, "get_node_uri", lambda: "http://me:1/")
    return team_links, impl, handed


def test_a_publisher_rospy_connects_to_meanwhile_is_not_handed_over_again(master_lists):
    team_links, impl, handed = master_lists
    # B's connection was given up (removed); while the settle passes, rospy connects it
    missing = team_links.connect_missing(
        "/bite/team", "bite/TeamMessage",
        wait=lambda seconds: impl.connections.append(_Connection("http://b:1/")))
    assert missing == [] and handed == []


def test_a_publisher_still_missing_after_the_settle_is_handed_over(master_lists):
    team_links, impl, handed = master_lists
    missing = team_links.connect_missing("/bite/team", "bite/TeamMessage",
                                         wait=lambda seconds: None)
    assert missing == ["http://b:1/"]
    assert handed == [["http://a:1/", "http://b:1/"]]
    assert [c.endpoint_id for c in impl.connections] == ["http://a:1/"], \
        "the given-up connection is gone, so rospy makes a new one"
