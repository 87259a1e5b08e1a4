"""What a monitor of bite/status sees while a barrier collects READYs."""
from bite.statusgate import StatusGate

VOTING = ("VOTING", ("e1",), (), "next:e1", ())
MONITORING = ("MONITORING", ("e1", "e2"), ("e1", "e2"), "", ())


def test_entering_a_barrier_shows_at_once_whom_it_waits_for():
    gate = StatusGate(0.1)
    assert gate.offer(MONITORING, (), "", 0.0)
    assert gate.offer(VOTING, ("r2", "r3"), "next:e1", 1.0)


def test_a_barrier_that_completes_quickly_shows_no_intermediate_lists():
    gate = StatusGate(0.1)
    assert gate.offer(VOTING, ("r2", "r3"), "next:e1", 1.0)
    assert not gate.offer(VOTING, ("r3",), "next:e1", 1.01), "one READY in"
    assert not gate.offer(VOTING, (), "next:e1", 1.02), "the last READY in"
    assert gate.offer(MONITORING, (), "", 1.03), "the decision goes out at once"
    assert gate.due is None, "and nothing is left to send"


def test_a_barrier_that_hangs_shows_whom_it_still_waits_for():
    gate = StatusGate(0.1)
    assert gate.offer(VOTING, ("r2", "r3"), "next:e1", 1.0)
    assert not gate.offer(VOTING, ("r3",), "next:e1", 1.01)
    assert gate.due == 1.01 + 0.1
    assert not gate.offer(VOTING, ("r3",), "next:e1", 1.05), "not due yet"
    assert gate.offer(VOTING, ("r3",), "next:e1", 1.11), "due: r3 is shown missing"
    assert gate.due is None
    assert not gate.offer(VOTING, ("r3",), "next:e1", 1.5), "an unchanged state"


def test_a_failure_declared_at_a_barrier_goes_out_at_once():
    gate = StatusGate(0.1)
    assert gate.offer(VOTING, ("r2", "r3"), "next:e1", 1.0)
    failed = VOTING[:4] + (("r3",),)
    assert gate.offer(failed, ("r2",), "next:e1", 1.01)
