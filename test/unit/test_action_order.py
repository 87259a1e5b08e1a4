"""The engine hands its shells each batch of actions in the order to carry them out, so
BITE.py and the simulation run one order (issue 48, item 4)."""
from bite.engine.outbox import Outbox
from bite.team.messages import (CallVote, EngineEvent, Entry, Send, StartEntry, StopEntry,
                                TeamMsg)
from helpers import sample_plan


def test_a_batch_comes_out_ready_and_the_vote_call_first_and_the_heartbeat_last():
    out = Outbox(sample_plan(), incarnation=1)
    entry = Entry("e1", "a", ("r1", "r2"))
    stop = StopEntry(entry, "Toggler", "'a' terminated")
    event = EngineEvent("STOP", "a", "Toggler", entry.team, "", "e1")
    call = CallVote(1, "vote", ("b",), entry.team)
    start = StartEntry(entry, "Toggler")
    out.send(TeamMsg(sender="r1", kind="HEARTBEAT"), 1.0)
    out.put(stop)
    out.put(event)
    out.send(TeamMsg(sender="r1", kind="READY", barrier="next:e1"), 1.0)
    out.put(start)
    out.put(call)
    batch = out.take()
    kinds = [a.msg.kind if isinstance(a, Send) else a for a in batch]
    assert kinds == ["READY", call, stop, event, start, "HEARTBEAT"], \
        "teammates' messages and the call first, local actions in the engine's order"
    assert out.take() == [], "a batch is handed over once"
