"""BITE.py's calls of ALLOCATE and VOTE services (bite.ros.nodes.methods) when the master or the
service does not answer: a call whose service lookup fails because the master just died
(test_master_loss once killed it at that moment) waits for the master instead of halting
the robot; a service that answered with an error is reported at once."""
import queue

import pytest
import rospy

from bite import protocols
from bite.team.messages import CallAllocate
from bite.ros.nodes import methods
class FakeProxy:
    """rospy's persistent ServiceProxy: each call takes the next outcome; an exception
    raised before the service was reached leaves `transport` None, as rospy's does."""

    outcomes = []
    made = []

    def __init__(self, name, srv_type, persistent=False):
        self.name, self.transport = name, None
        FakeProxy.made.append(self)

    def __call__(self, nodes, team):
        outcome = FakeProxy.outcomes.pop(0)
        reached, result = outcome
        if reached:
            self.transport = object()
        if isinstance(result, Exception):
            raise result
        return result

    def close(self):
        pass


class Answer:
    node = "patrol"
    newTeam = ["robot1"]
    params = "p"


@pytest.fixture
def caller(monkeypatch):
    monkeypatch.setattr(methods.rospy, "ServiceProxy", FakeProxy)
    monkeypatch.setattr(methods.rospy, "wait_for_service", lambda name, timeout: None)
    monkeypatch.setattr(methods, "RETRY_PAUSE", 0.0)
    FakeProxy.made.clear()
    answers = queue.Queue()
    return methods.MethodCaller("robot1", answers.put, timeout=5.0), answers


def ask(caller):
    made, answers = caller
    made._run(CallAllocate(request=7, method="allocate_half", nodes=("patrol",),
                           team=("robot1",)))
    return answers.get_nowait()


def test_a_lookup_that_found_no_master_is_asked_again(caller):
    FakeProxy.outcomes[:] = [(False, rospy.ServiceException("unable to contact master")),
                             (False, rospy.ServiceException("unable to connect to service: "
                                                            "[Errno 111] refused")),
                             (True, Answer())]
    assert ask(caller) == ("allocate", 7, "patrol", ("robot1",), "p")
    assert len(FakeProxy.made) == 3


def test_a_service_that_answered_with_an_error_is_reported_once(caller):
    FakeProxy.outcomes[:] = [(True, rospy.ServiceException("service cannot process "
                                                           "request: KeyError"))]
    kind, request, detail = ask(caller)
    assert (kind, request) == ("method_error", 7) and "KeyError" in detail
    assert len(FakeProxy.made) == 1


def test_a_service_of_another_type_is_reported_once(caller):
    FakeProxy.outcomes[:] = [(False, rospy.ServiceException(
        "unable to connect to service: remote error reported: request from [/robot1/bite]:"
        " md5sums do not match"))]
    kind, _, detail = ask(caller)
    assert kind == "method_error" and "md5sums" in detail
    assert len(FakeProxy.made) == 1


def test_a_master_that_never_comes_back_ends_in_an_error_at_the_deadline(caller):
    made, _ = caller
    made._timeout = 0.0
    FakeProxy.outcomes[:] = [(False, rospy.ServiceException("unable to contact master"))]
    kind, _, detail = ask(caller)
    assert kind == "method_error" and "unable to contact master" in detail


def test_a_method_the_node_serves_itself_is_answered_without_a_service(caller):
    _, answers = caller
    here = methods.MethodCaller("robot2", answers.put, timeout=5.0,
                                local={"allocate": dict(protocols.ALLOCATE_METHODS)})
    team = ("robot1", "robot2", "robot3", "robot4")
    here.call(CallAllocate(request=3, method="allocate_half", nodes=("a", "b"), team=team))
    kind, request, node, new_team, params = answers.get_nowait()
    expected = protocols.allocate_half(("a", "b"), team, "robot2")
    assert (kind, request, node, new_team) == ("allocate", 3, expected.node,
                                               tuple(expected.team))
    assert FakeProxy.made == []


def test_an_error_of_a_method_served_here_is_a_method_error(caller):
    _, answers = caller
    here = methods.MethodCaller("robot9", answers.put, timeout=5.0,
                                local={"allocate": {"allocate_half": _refuse}})
    here.call(CallAllocate(request=4, method="allocate_half", nodes=("a",), team=("r1",)))
    kind, request, detail = answers.get_nowait()
    assert (kind, request) == ("method_error", 4) and "not in the team" in detail


def _refuse(nodes, team, robot):
    raise ValueError(f"{robot} is not in the team")
