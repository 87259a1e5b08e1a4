"""BITE.py's behaviour launcher starts even when the master's answers are lost now and
then (across a lossy link, test_netns): roslaunch gives up at the first question that
times out, with its own error or the socket's, and the start is tried again."""
import roslaunch
import pytest

from bite.ros import spawner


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


def test_it_gives_up_after_its_patience(flaky, monkeypatch):
    monkeypatch.setattr(spawner, "LAUNCHER_PATIENCE", 0.0)
    flaky.failures[:] = [TimeoutError("timed out")]
    with pytest.raises(TimeoutError):
        spawner.Spawner._start_launcher()
