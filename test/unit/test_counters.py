"""What a node publishes on bite/counters: its engine's counts and its channel's, added."""
from bite.team.messages import Counters


def test_two_counts_add_up_and_neither_changes():
    engine, channel = Counters(), Counters()
    engine.count(engine.sent, "READY", 3)
    engine.count(engine.dropped, "from_failed")
    channel.count(channel.dropped, "from_failed", 2)
    channel.count(channel.dropped, "bad_tag")
    total = engine.plus(channel)
    assert total == Counters({"READY": 3}, {}, {"from_failed": 3, "bad_tag": 1})
    assert engine.dropped == {"from_failed": 1} and channel.sent == {}
