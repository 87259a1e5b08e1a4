"""A robot's timing as its launch file sets it: the heartbeat period, unless set, is a
quarter of the failure timeout, so a large team given a long timeout is not flooded with
heartbeats; one that is set is kept."""
import pytest

from bite.ros import settings


def read(monkeypatch, **params):
    """BITE.py's settings with these /bite/ parameters and no others."""
    monkeypatch.setattr(settings, "param", lambda name, default: params.get(name, default))
    return settings.read_settings(["bite", "robot1", "robot1,robot2"], "BITE.py",
                                  need_team=True)


def test_by_default_a_robot_beats_twice_a_second(monkeypatch):
    made = read(monkeypatch)
    assert (made.failure_timeout, made.heartbeat_period) == (2.0, 0.5)


def test_a_longer_failure_timeout_brings_fewer_heartbeats(monkeypatch):
    made = read(monkeypatch, failure_timeout=15.0)
    assert made.heartbeat_period == 3.75
    assert made.engine_config().heartbeat_period == 3.75


def test_a_heartbeat_period_that_is_set_is_kept(monkeypatch):
    made = read(monkeypatch, failure_timeout=15.0, heartbeat_period=0.5)
    assert made.engine_config().heartbeat_period == 0.5


def test_a_heartbeat_period_too_long_for_the_timeout_is_refused(monkeypatch):
    with pytest.raises(settings.SettingsError, match="heartbeat_period .* less than half"):
        read(monkeypatch, failure_timeout=1.0, heartbeat_period=0.5)
