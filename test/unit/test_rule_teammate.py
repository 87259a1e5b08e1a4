"""Table test of a teammate's standing (test/unit/rules/teammate.table): each line is a
sequence of what Peers is told about one teammate, and the record it must leave. A
change of a rule shows here as the one line that names it."""
import os

import pytest

from bite.engine.peers import Peers

TABLE = os.path.join(os.path.dirname(__file__), "rules", "teammate.table")
FRESH = {"finish": "running", "stopped": False, "declared": False, "declares_me": False,
         "unsettled": False, "restarted": False, "repair_pending": False,
         "readmitted_at": None}


def cases():
    with open(TABLE, encoding="utf-8") as handle:
        for number, line in enumerate(handle, 1):
            line = line.strip()
            if line and not line.startswith("#"):
                events, _, expected = line.partition("=>")
                yield pytest.param(events.split(), expected.split(), id=f"line{number}")


def tell(peers: Peers, event: str, now: float) -> None:
    if event == "stopped":                  # a heartbeat says it halted with an error
        from bite.team.messages import TeamMsg
        peers.heartbeat(TeamMsg(sender="r2", kind="HEARTBEAT", phase="HALTED_NOT_OK"), now)
    elif event == "readmit":
        peers.readmit("r2", now)
    else:
        getattr(peers, event)("r2")


@pytest.mark.parametrize("events,expected", list(cases()))
def test_the_standing_left_by_each_sequence(events, expected):
    peers = Peers("r1", ("r1", "r2", "r3"), failure_timeout=2.0)
    for step, event in enumerate(events):
        tell(peers, event, float(step))
    record = peers.standing("r2")
    got = {field: getattr(record, field) for field in FRESH}
    got["finish"] = record.finish.value
    want = dict(FRESH)
    for item in expected:
        field, _, value = item.partition("=")
        want[field] = value if value else (got[field] if field == "readmitted_at" else True)
        if field == "readmitted_at":
            assert got[field] is not None, f"{events}: readmitted_at is set"
    assert got == want, f"after {' '.join(events)}"


def test_a_departure_comes_only_after_a_halt():
    peers = Peers("r1", ("r1", "r2"), failure_timeout=2.0)
    with pytest.raises(AssertionError):
        peers.departed("r2")


def test_the_views_are_values_nobody_can_change_the_team_through():
    peers = Peers("r1", ("r1", "r2", "r3"), failure_timeout=2.0)
    peers.declare("r2")
    failed = peers.failed
    assert failed == {"r2"} and isinstance(failed, frozenset)
    peers.standing("r3").declared = True            # a copy
    assert not peers.is_failed("r3") and peers.failed == {"r2"}
