"""What the main node passes on to its knowledge base (bite.knowledge.feed)."""
from bite.knowledge.feed import KnowledgeFeed
from bite.team.messages import TeamMsg


def beat(sender, *stack):
    return TeamMsg(sender=sender, kind="HEARTBEAT", stack=tuple(stack))


def test_fact_messages_addressed_to_it_always_barrier_messages_never():
    feed = KnowledgeFeed("robot1")
    for kind in ("FACT", "NACK", "DIGEST", "ACK"):
        to_us = TeamMsg(sender="robot2", kind=kind, recipients=("robot1", "robot3"),
                        seqs=(4, 5))
        assert feed.wants(to_us, 0.0)
        assert feed.wants(to_us, 0.0)
        assert not feed.wants(TeamMsg(sender="robot2", kind=kind, recipients=("robot3",),
                                      seqs=(4,)), 0.0)
    for kind in ("READY", "COMMIT"):
        assert not feed.wants(TeamMsg(sender="robot2", kind=kind,
                                      recipients=("robot1",)), 0.0)


def test_heartbeats_only_when_the_teammate_stack_changed():
    feed = KnowledgeFeed("robot1", refresh=5.0)
    assert feed.wants(beat("robot2", "patrol@1"), 0.0)           # first one
    assert not feed.wants(beat("robot2", "patrol@1"), 0.5)       # unchanged
    assert feed.wants(beat("robot3", "patrol@1"), 0.5)           # another teammate
    assert feed.wants(beat("robot2", "patrol@1", "search@2"), 1.0)
    assert not feed.wants(beat("robot2", "patrol@1", "search@2"), 1.5)
    assert feed.wants(beat("robot2", "patrol@1"), 2.0)           # back again


def test_an_unchanged_stack_is_passed_on_again_after_the_refresh():
    feed = KnowledgeFeed("robot1", refresh=5.0)
    assert feed.wants(beat("robot2", "hold@1"), 0.0)
    assert not feed.wants(beat("robot2", "hold@1"), 4.9)
    assert feed.wants(beat("robot2", "hold@1"), 5.0)
    assert not feed.wants(beat("robot2", "hold@1"), 9.9)
