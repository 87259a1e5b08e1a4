"""BITE.py's behaviour launcher starts even when the master's answers are lost now and
then (across a lossy link, test_netns) or late (a master busy with the start of 32
robots): roslaunch gives up at the first question that times out, with its own error or
the socket's, and the start is tried again; past its patience only while the master's
port does not refuse connections."""
import socket

import roslaunch
import pytest

from bite.ros.link import master_watch

from bite.ros.process import spawner
class FlakyLaunch:
    """roslaunch's ROSLaunch whose first starts fail as they did across the lossy link."""

    failures = []
    made = []

    def __init__(self):
        FlakyLaunch.made.append(self)

    def start(self):
        if FlakyLaunch.failures:
            raise FlakyLaunch.failures.pop(0)


@pytest.fixture
def flaky(monkeypatch):
    monkeypatch.setattr(roslaunch.scriptapi, "ROSLaunch", FlakyLaunch)
    FlakyLaunch.made.clear()
    return FlakyLaunch


def test_a_question_to_the_master_that_times_out_is_asked_again(flaky):
    flaky.failures[:] = [TimeoutError("timed out"),
                         roslaunch.core.RLException("could not contact master")]
    launch = spawner.Spawner._start_launcher()
    assert len(flaky.made) == 3 and launch is flaky.made[-1]


def test_it_gives_up_after_its_patience_where_the_master_port_refuses(flaky, monkeypatch):
    monkeypatch.setattr(spawner, "LAUNCHER_PATIENCE", 0.0)
    monkeypatch.setattr(spawner, "master_refuses", lambda: True)
    flaky.failures[:] = [TimeoutError("timed out")]
    with pytest.raises(TimeoutError):
        spawner.Spawner._start_launcher()
    assert len(flaky.made) == 1


def test_a_busy_master_is_asked_again_past_that_patience(flaky, monkeypatch):
    monkeypatch.setattr(spawner, "LAUNCHER_PATIENCE", 0.0)
    monkeypatch.setattr(spawner, "master_refuses", lambda: False)
    flaky.failures[:] = [roslaunch.core.RLException("could not contact master")]
    launch = spawner.Spawner._start_launcher()
    assert len(flaky.made) == 2 and launch is flaky.made[-1]


def test_even_a_busy_master_is_given_up_on_at_last(flaky, monkeypatch):
    monkeypatch.setattr(spawner, "LAUNCHER_PATIENCE", 0.0)
    monkeypatch.setattr(spawner, "LAUNCHER_BUSY_PATIENCE", 0.0)
    monkeypatch.setattr(spawner, "master_refuses", lambda: False)
    flaky.failures[:] = [roslaunch.core.RLException("could not contact master")]
    with pytest.raises(roslaunch.core.RLException):
        spawner.Spawner._start_launcher()


def test_a_master_port_that_takes_connections_does_not_refuse(monkeypatch):
    with socket.socket() as listening:
        listening.bind(("127.0.0.1", 0))
        listening.listen(1)          # taken by the kernel, never answered, as a busy master
        port = listening.getsockname()[1]
        monkeypatch.setattr(master_watch.rosgraph, "get_master_uri",
                            lambda: f"http://127.0.0.1:{port}/")
        assert not master_watch.master_refuses()
    assert master_watch.master_refuses()      # now nobody listens there
