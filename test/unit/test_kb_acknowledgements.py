"""Digests go only where something is unacknowledged: a quiet team exchanges none, a
lost tail is still found, and an acknowledgement counts only for the start of the
knowledge base it was made for."""
import random

from bite.knowledge.base import KnowledgeBase
from bite.team.messages import ACK, DIGEST, FACT, Send, TeamMsg
from helpers import sample_plan

PLAN = sample_plan()
TEAM = ("robot1", "robot2", "robot3")
KEY = sorted(PLAN.condition_keys())[0]      # sent to the whole team


class Channel:
    """The team topic between knowledge bases on one virtual clock: every message sent
    is offered to every other one, unless `lose` says this copy is lost."""

    def __init__(self, kbs, lose=lambda msg, to: False):
        self.kbs = kbs
        self.lose = lose
        self.sent = []            # (time, message), all that was sent
        self.now = 0.0

    def carry(self, actions, sender):
        pending = [(a.msg, sender) for a in actions if isinstance(a, Send)]
        while pending:
            msg, sender = pending.pop(0)
            self.sent.append((self.now, msg))
            for name, kb in self.kbs.items():
                if name != sender and not self.lose(msg, name):
                    pending += [(a.msg, name) for a in kb.on_message(msg, self.now)
                                if isinstance(a, Send)]

    def run(self, until, step=0.05):
        while self.now < until:
            self.now = round(self.now + step, 6)
            for name, kb in self.kbs.items():
                if kb.next_deadline() <= self.now:
                    self.carry(kb.on_tick(self.now), name)

    def kinds_sent(self, since):
        return [m.kind for t, m in self.sent if t > since]


def team(incarnation=0):
    return {r: KnowledgeBase(r, PLAN, TEAM, incarnation=incarnation) for r in TEAM}


def test_a_quiet_team_stops_sending_digests_once_each_start_is_acknowledged():
    channel = Channel(team())
    channel.run(2.0)
    assert channel.kinds_sent(0.0).count(DIGEST) == 3, "one digest each, at the start"
    assert channel.kinds_sent(0.0).count(ACK) == 3, "answered by one ACK each"
    channel.run(30.0)
    assert channel.kinds_sent(2.0) == [], "then nothing, however long the team is idle"


def test_an_update_is_followed_by_digests_until_every_recipient_acknowledged_it():
    channel = Channel(team())
    channel.run(2.0)
    channel.carry(channel.kbs["robot1"].local_update(KEY, "True", channel.now), "robot1")
    channel.run(10.0)
    later = [(m.kind, m.sender, m.recipients) for t, m in channel.sent if t >= 2.0]
    assert later[0] == (FACT, "robot1", ("robot2", "robot3"))
    assert later[1:] == [(DIGEST, "robot1", ("robot2", "robot3")),
                         (ACK, "robot2", ("robot1",)), (ACK, "robot3", ("robot1",))], \
        "one round of digest and acknowledgements, then quiet"


def test_a_lost_tail_is_found_though_the_team_is_otherwise_quiet():
    """robot1's last update never reaches robot2, nor do its first two digests and
    robot2's first answer: robot1 goes on asking until robot2 has it."""
    losses = {"fact": 1, "digest": 2, "ack": 1}

    def lose(msg, to):
        for kind, name in ((FACT, "fact"), (DIGEST, "digest")):
            if msg.kind == kind and msg.sender == "robot1" and to == "robot2" and \
                    losses[name] and channel.now >= 2.0:
                losses[name] -= 1
                return True
        if msg.kind == ACK and msg.sender == "robot2" and to == "robot1" and \
                losses["ack"] and channel.now >= 2.0:
            losses["ack"] -= 1
            return True
        return False
    channel = Channel(team(), lose)
    channel.run(2.0)
    channel.carry(channel.kbs["robot1"].local_update(KEY, "True", channel.now), "robot1")
    channel.run(20.0)
    assert losses == {"fact": 0, "digest": 0, "ack": 0}
    assert channel.kbs["robot2"].value(KEY) == "True"
    assert channel.kinds_sent(10.0) == [], "and quiet once it has"


def test_an_acknowledgement_made_for_an_earlier_start_is_not_counted():
    """robot2 answers a digest of robot1's earlier start after robot1 restarted: robot1
    keeps sending digests until robot2 acknowledges the start it is in now."""
    one = KnowledgeBase("robot1", PLAN, ("robot1", "robot2"), incarnation=2)
    stale = TeamMsg(sender="robot2", kind=ACK, recipients=("robot1",), seqs=(5,),
                    incarnations=(1,), incarnation=7)
    one.on_message(stale, 0.5)
    sent = [a.msg for a in one.on_tick(1.0) if isinstance(a, Send)]
    assert [(m.kind, m.recipients) for m in sent] == [(DIGEST, ("robot2",))]
    fresh = TeamMsg(sender="robot2", kind=ACK, recipients=("robot1",), seqs=(0,),
                    incarnations=(2,), incarnation=7)
    one.on_message(fresh, 1.5)
    assert [a for a in one.on_tick(2.0) if isinstance(a, Send)] == []


def test_a_restarted_knowledge_base_is_caught_up_by_a_quiet_team():
    """Nobody writes after robot2's knowledge base restarts: its first digest tells the
    others of its new start, and they send it what it needs."""
    channel = Channel(team(incarnation=1))
    channel.carry(channel.kbs["robot1"].local_update(KEY, "True", 0.0), "robot1")
    channel.run(5.0)
    channel.kbs["robot2"] = KnowledgeBase("robot2", PLAN, TEAM, incarnation=2)
    channel.run(10.0)
    assert channel.kbs["robot2"].value(KEY) == "True"
    assert channel.kinds_sent(8.0) == []


def test_a_teammate_held_failed_is_sent_no_digests_until_it_is_back():
    channel = Channel(team(), lambda msg, to: to == "robot3")
    one = channel.kbs["robot1"]
    one.on_local_stack([], 0.0, failed=["robot3"])
    channel.run(5.0)
    assert not [m for t, m in channel.sent if m.kind == DIGEST and m.sender == "robot1"
                and "robot3" in m.recipients]
    one.on_local_stack([], channel.now, failed=[])
    channel.run(7.0)
    assert [m for t, m in channel.sent if m.kind == DIGEST and m.sender == "robot1"
            and "robot3" in m.recipients]


def test_under_heavy_loss_every_update_arrives_and_the_team_falls_quiet():
    rnd = random.Random(4)
    channel = Channel(team(), lambda msg, to: rnd.random() < 0.4)
    for i in range(20):
        writer = TEAM[i % 3]
        channel.carry(channel.kbs[writer].local_update(KEY, str(i), channel.now), writer)
        channel.run(channel.now + 0.3)
    channel.run(120.0)
    values = {kb.value(KEY) for kb in channel.kbs.values()}
    assert len(values) == 1, values
    assert channel.kinds_sent(110.0) == [], "every tail acknowledged in the end"
