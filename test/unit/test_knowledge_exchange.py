"""Knowledge exchange is exact: routed to who needs it, once, never echoed, never lost."""
import collections
import random

import pytest

from bite.knowledge.base import Deliver, KnowledgeBase
from bite.knowledge.facts import Latest, Priority, TrustAll
from bite.team.messages import FACT, HEARTBEAT, Send, TeamMsg
from bite.sim.simulation import NetConfig, Simulation
from bite.sim.host import sample_behaviors
from bite.team.stackinfo import StackItem
from helpers import counting_wait_for_information, sample_plan

PLAN = sample_plan()


def robots(n):
    return [f"robot{i}" for i in range(1, n + 1)]


class Recorder:
    """Wraps every robot's knowledge base to log what it sent per local update."""

    def __init__(self, sim):
        self.sim = sim
        self.updates = []          # (robot, fact, recipients, messages, interested)
        self.deliveries = collections.Counter()
        self.made = {}             # version ident -> virtual time it was made
        for robot in sim.robots.values():
            self._wrap(robot)

    def _interested(self, origin, key):
        if key in PLAN.condition_keys():
            return {r for r in self.sim.robots if r != origin}
        return {name for name, r in self.sim.robots.items() if name != origin and any(
            key in PLAN.dependency_keys(e.node) for e in r.engine.stack
            if e.ident in r.engine.running)}

    def _wrap(self, robot):
        kb = robot.kb
        local_update = kb.local_update

        def recorded(key, value, now, to=()):
            actions = local_update(key, value, now, to)
            sends = [a.msg for a in actions if isinstance(a, Send) and a.msg.kind == FACT]
            recipients = [r for m in sends for r in m.recipients]
            fact = kb.store.believed(key)
            self.updates.append((robot.name, fact, recipients, len(sends),
                                 self._interested(robot.name, key)))
            self.made[fact.ident] = self.sim.now
            return actions
        kb.local_update = recorded
        for name in ("local_update", "on_message", "on_inform"):
            original = getattr(kb, name)

            def counted(*args, _original=original, _robot=robot.name):
                actions = _original(*args)
                for action in actions:
                    if isinstance(action, Deliver):
                        for entry in action.entries:
                            self.deliveries[(_robot, entry, action.fact.ident)] += 1
                return actions
            setattr(kb, name, counted)


@pytest.mark.parametrize("n,seed", [(3, 1), (5, 2), (8, 3)])
def test_messages_per_update_at_most_the_interested_robots(n, seed):
    sim = Simulation(PLAN, robots(n), seed=seed)
    rec = Recorder(sim)
    assert sim.run()
    assert rec.updates
    for origin, fact, recipients, messages, interested in rec.updates:
        assert origin not in recipients, "never echoed back to the origin"
        assert messages <= 1, "one team message per update"
        assert messages <= len(interested)
        assert set(recipients) <= interested | {origin}
    assert max(rec.deliveries.values()) == 1, "each version reaches an entry once"


@pytest.mark.parametrize("seed", range(5))
def test_every_report_is_delivered_exactly_once_despite_loss(seed):
    """Every EnemyFound a teammate makes while a robot patrols reaches that robot, and no
    entry gets a version twice, with 25% loss, duplication and reordering (NACK/DIGEST)."""
    net = NetConfig(delay=0.003, jitter=0.004, drop=0.25, duplicate=0.15)
    sim = Simulation(PLAN, robots(4), seed=seed, net=net)
    rec = Recorder(sim)
    assert sim.run()
    assert max(rec.deliveries.values()) == 1
    reports = [(o, f) for o, f, _r, _m, _i in rec.updates if f.key == "EnemyFound"]
    assert len(reports) >= 10
    got = collections.defaultdict(set)
    for (robot, _entry, ident) in rec.deliveries:
        got[robot].add(ident)
    checked = 0
    for name in sim.robots:
        starts = [t.time for t in sim.lines(name, "START") if t.node == "patrol"]
        stops = [t.time for t in sim.lines(name, "STOP") if t.node == "patrol"]
        assert len(starts) == len(stops) == 2, "two patrol rounds"
        for begin, end in zip(starts, stops):
            for origin, fact in reports:
                made = rec.made[fact.ident]
                if origin != name and begin + 0.5 < made < end - 1.5:
                    checked += 1
                    assert fact.ident in got[name], f"{name} never got {fact}"
    assert checked >= 10


def test_two_robots_wait_for_information_counts_five_once_each():
    counts = []
    counting = counting_wait_for_information(lambda instance, n: counts.append((instance, n)))
    sim = Simulation(PLAN, robots(2), seed=11, behaviors=dict(sample_behaviors(),
                                                                        WaitForInformation=counting))
    assert sim.run()
    per_instance = collections.defaultdict(list)
    for instance, n in counts:
        per_instance[instance].append(n)
    assert len(per_instance) == 2, "one WaitForInformation per round"
    for numbers in per_instance.values():
        assert numbers[:5] == [1, 2, 3, 4, 5]


def kb_team(n, policy):
    team = robots(n)
    kbs = {r: KnowledgeBase(r, PLAN, team, policy()) for r in team}
    for i, r in enumerate(team):
        items = [StackItem("patrol", f"patrol{i}", tuple(team), 0.0).format()]
        beat = TeamMsg(sender=r, kind=HEARTBEAT, stack=tuple(items))
        for other in team:
            if other != r:
                kbs[other].on_message(beat, 0.0)
    return kbs


def exchange(kbs, first, rnd, drop, until=20.0):
    """Deliver messages among KBs in random order with loss, ticking until quiet."""
    queue = [(m, s) for s, msgs in first.items() for m in msgs]
    now = 0.0
    while now < until:
        rnd.shuffle(queue)
        nxt = []
        for msg, sender in queue:
            for name, kb in kbs.items():
                if name != sender and rnd.random() >= drop:
                    nxt += [(a.msg, name) for a in kb.on_message(msg, now)
                            if isinstance(a, Send)]
        now += 0.1
        for name, kb in kbs.items():
            nxt += [(a.msg, name) for a in kb.on_tick(now) if isinstance(a, Send)]
        queue = nxt
    return kbs


@pytest.mark.parametrize("policy", [Latest, lambda: Priority(["robot3", "robot1"])])
@pytest.mark.parametrize("seed", range(10))
def test_concurrent_conflicting_writes_converge(policy, seed):
    kbs = kb_team(5, policy)
    rnd = random.Random(seed)
    first = {}
    for name, kb in kbs.items():
        first[name] = [a.msg for a in kb.local_update("EnemyFound", f"from-{name}", 1.0)
                       if isinstance(a, Send)]
    exchange(kbs, first, rnd, drop=0.3)
    values = {kb.value("EnemyFound") for kb in kbs.values()}
    assert len(values) == 1, values


def test_trust_all_is_the_original_and_may_disagree():
    kbs = kb_team(2, TrustAll)
    a = [m.msg for m in kbs["robot1"].local_update("K", "one", 1.0) if isinstance(m, Send)]
    b = [m.msg for m in kbs["robot2"].local_update("K", "two", 1.0) if isinstance(m, Send)]
    # the keys are not routed (nobody depends on K): each keeps its own, as in the original
    assert a == [] and b == []
    assert kbs["robot1"].value("K") != kbs["robot2"].value("K")


def test_catch_up_gives_the_current_value_without_firing_on_receive():
    kb1 = KnowledgeBase("robot1", PLAN, robots(2))
    kb2 = KnowledgeBase("robot2", PLAN, robots(2))
    kb1.local_update("EnemyFound", "robot1", 1.0)   # nobody depends on it yet
    kb2.on_local_stack([StackItem("patrol", "p2", ("robot1", "robot2"), 5.0)], 5.0)
    beat = TeamMsg(sender="robot2", kind=HEARTBEAT, stack=(
        StackItem("patrol", "p2", ("robot1", "robot2"), 5.0).format(),))
    sends = [a.msg for a in kb1.on_message(beat, 5.1) if isinstance(a, Send)]
    assert len(sends) == 1 and sends[0].recipients == ("robot2",)
    actions = kb2.on_message(sends[0], 5.2)
    assert kb2.value("EnemyFound") == "robot1"
    assert not [a for a in actions if isinstance(a, Deliver)], "the past is not re-counted"
    later = [a.msg for a in kb1.local_update("EnemyFound", "robot1", 6.0)
             if isinstance(a, Send)]
    assert [a for a in kb2.on_message(later[0], 6.1) if isinstance(a, Deliver)]


def test_only_this_robots_own_condition_facts_are_handed_to_its_engine():
    """The engine reads teammates' FACT messages itself; the knowledge base hands it only
    what a local behaviour wrote, so no fact reaches the engine twice."""
    from bite.knowledge.base import ToEngine
    team = robots(2)
    kb = KnowledgeBase("robot1", PLAN, team)
    key = sorted(PLAN.condition_keys())[0]
    out = kb.local_update(key, "True", 1.0)
    assert [a.fact.key for a in out if isinstance(a, ToEngine)] == [key]
    peer = KnowledgeBase("robot2", PLAN, team)
    sent = [a.msg for a in peer.local_update(key, "False", 1.1)
            if isinstance(a, Send) and a.msg.kind == FACT]
    assert sent and "robot1" in sent[0].recipients
    out = kb.on_message(sent[0], 1.2)
    assert kb.store.has(sent[0].facts[0]), "the knowledge base keeps the teammate's fact"
    assert not [a for a in out if isinstance(a, ToEngine)]


def test_a_broadcast_reaches_the_listed_robots_though_nobody_depends_on_its_key():
    """The original's broadcast(to, key, value): an update the listed robots receive."""
    team = robots(3)
    sender = KnowledgeBase("robot1", PLAN, team)
    quiet = [a.msg for a in sender.local_update("Flank", "left", 0.0) if isinstance(a, Send)]
    assert quiet == [], "nobody depends on Flank: an update alone goes nowhere"
    sent = [a.msg for a in sender.local_update("Flank", "right", 0.1, to=["robot3", "x"])
            if isinstance(a, Send)]
    assert [(m.kind, m.recipients) for m in sent] == [(FACT, ("robot3",))]
    receiver = KnowledgeBase("robot3", PLAN, team)
    receiver.on_local_stack([StackItem("patrol", "e1", tuple(team), 0.0)], 0.2)
    out = receiver.on_message(sent[0], 0.2)
    assert receiver.value("Flank") == "right"
    assert [a.fact.value for a in out if isinstance(a, Deliver)] == ["right"]


def test_a_running_entry_whose_team_changes_hears_its_new_team():
    """A teammate declared failed mid-entry: the entry runs on with fewer robots, and its
    behaviour, counting its teammates, must know it (and one attaching later too)."""
    from bite.knowledge.facts import TEAM_KEY, TEAM_ORIGIN
    kb = KnowledgeBase("robot1", PLAN, robots(3))
    assert kb.on_local_stack([StackItem("initialize", "e1", robots(3), 0.0)], 0.0) == []
    out = kb.on_local_stack([StackItem("initialize", "e1", ("robot1", "robot2"), 0.0),
                             StackItem("move_to_destination", "e2", ("robot1", "robot2"),
                                       1.0)], 1.0)
    changes = [a for a in out if isinstance(a, Deliver)]
    assert [(a.entries, a.fact.key, a.fact.value, a.fact.origin) for a in changes] == \
        [(("e1",), TEAM_KEY, "robot1,robot2", TEAM_ORIGIN)], "only the entry that changed"
    assert kb.attach("e1")[-1] == changes[0].fact, "a late process gets it from its backlog"
    assert kb.value(TEAM_KEY) == "False", "no fact of the store: never sent, never fused"
    again = kb.on_local_stack([StackItem("initialize", "e1", robots(3), 0.0)], 2.0)
    assert [a.fact.value for a in again if isinstance(a, Deliver)] == \
        ["robot1,robot2,robot3"], "readmitted: the team grows back"
    assert again[0].fact.ident != changes[0].fact.ident, "a new version each change"
    # the stack still names robot3 (the others go on with the entry, no repair), but the
    # engine holds it failed: the behaviour must not wait for it
    held = kb.on_local_stack([StackItem("initialize", "e1", robots(3), 0.0)], 3.0,
                             failed=["robot3"])
    assert [a.fact.value for a in held if isinstance(a, Deliver)] == ["robot1,robot2"]


def test_a_lost_version_is_asked_for_by_its_sequence_and_sent_again():
    """robot2 misses robot1's second update: the third shows the gap, robot2's NACK names
    sequence 2 in its seqs, and robot1 sends that version again, not as a catch-up."""
    kbs = kb_team(2, lambda: None)
    one, two = kbs["robot1"], kbs["robot2"]
    sent = [next(a.msg for a in one.local_update("EnemyFound", str(i), 1.0 + i)
                 if isinstance(a, Send)) for i in range(3)]
    assert [m.seqs for m in sent] == [(1,), (2,), (3,)]
    two.on_message(sent[0], 2.0)
    two.on_message(sent[2], 2.1)
    nacks = [a.msg for a in two.on_tick(2.5) if isinstance(a, Send) and a.msg.kind == "NACK"]
    assert [(m.recipients, m.seqs) for m in nacks] == [(("robot1",), (2,))]
    again = [a.msg for a in one.on_message(nacks[0], 2.6) if isinstance(a, Send)]
    assert [(m.kind, m.seqs, m.facts, m.catchup) for m in again] == \
        [("FACT", (2,), sent[1].facts, False)]
    two.on_message(again[0], 2.7)
    assert not [a for a in two.on_tick(3.5) if isinstance(a, Send) and a.msg.kind == "NACK"], \
        "the gap is closed: nothing more is asked"


def test_a_knowledge_base_not_told_its_team_reads_the_heartbeats_heard_before_it_learnt_it():
    """KnowledgeBase.py started the original's way (no team among its arguments) learns
    the team from its main node's first stack. A teammate's heartbeat that came before
    (over datagrams they come at once) still routes this robot's next fact to it."""
    kb = KnowledgeBase("robot1", PLAN, ["robot1"])
    item = StackItem("patrol", "p2", ("robot1", "robot2"), 1.0)
    beat = TeamMsg(sender="robot2", kind=HEARTBEAT, stack=(item.format(),))
    stranger = TeamMsg(sender="robot9", kind=HEARTBEAT, stack=(item.format(),))
    kb.on_message(beat, 1.1)
    kb.on_message(stranger, 1.1)
    kb.set_team(["robot1", "robot2"], 1.2)
    sends = [a.msg for a in kb.local_update("EnemyFound", "robot1", 2.0)
             if isinstance(a, Send)]
    assert [m.recipients for m in sends] == [("robot2",)], \
        "robot2 runs patrol, which depends on EnemyFound"
    assert kb.counters.dropped == {"foreign_sender": 1}, "the stranger's heartbeat, once known"
