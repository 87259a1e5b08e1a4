"""Sending on what a teammate does not hear (bite.engine.relay): which messages go on,
how a copy counts where it arrives, how it is signed and checked, and a team whose
robots each miss one teammate deciding together through the others."""
from dataclasses import replace

from bite.team import causes
from bite.team.auth import Authenticator
from bite.engine.peers import Peers
from bite.engine.relay import Relay
from bite.team.messages import COMMIT, HEARTBEAT, READY, TeamMsg
from bite.sim.simulation import Simulation
from bite.team.validate import refusal
from helpers import sample_plan

TEAM = ("r1", "r2", "r3", "r4")
FRESH = 2.0


def relay_at(robot="r2", hears=None):
    """`robot`'s Relay, having read one heartbeat of each teammate in `hears` (whom
    that teammate says it hears: () for everyone)."""
    peers = Peers(robot, TEAM, 2.0)
    for member, heard in (hears or {}).items():
        peers.heartbeat(TeamMsg(sender=member, kind=HEARTBEAT, heard=heard), 0.0)
    return Relay(robot, peers, remember=64, fresh=FRESH), peers


def ready(sender="r1", counter=7, stamp=10.0, team=TEAM, **fields):
    return TeamMsg(sender=sender, kind=READY, barrier="expand:abc", team=team,
                   counter=counter, incarnation=3, stamp=stamp, **fields)


def test_a_ready_goes_on_to_a_teammate_that_hears_this_robot_but_not_its_sender():
    relay, _ = relay_at(hears={"r3": ("r3", "r2", "r4")})    # r3 does not hear r1
    copy = relay.copy_of(ready(), 10.5)
    assert copy == replace(ready(), via="r2"), "the sender's message, as it is"
    commit = TeamMsg(sender="r1", kind=COMMIT, barrier="next:abc", team=TEAM, stamp=10.0)
    assert relay.copy_of(commit, 10.5).via == "r2"


def test_nothing_goes_on_while_everyone_hears_everyone():
    relay, _ = relay_at(hears={"r1": (), "r3": (), "r4": ()})
    assert relay.copy_of(ready(), 10.5) is None


def test_not_to_a_teammate_that_does_not_hear_this_robot_either():
    relay, _ = relay_at(hears={"r3": ("r3", "r4")})
    assert relay.copy_of(ready(), 10.5) is None


def test_heartbeats_copies_old_messages_and_retransmissions_do_not_go_on():
    relay, _ = relay_at(hears={"r3": ("r3", "r2", "r4")})
    beat = TeamMsg(sender="r1", kind=HEARTBEAT, stamp=10.0)
    assert relay.copy_of(beat, 10.5) is None, "readmission needs the sender heard itself"
    assert relay.copy_of(ready(via="r4"), 10.5) is None, "one hop: copies do not circle"
    assert relay.copy_of(ready(stamp=5.0), 10.5) is None, "older than the failure timeout"
    assert relay.copy_of(ready(), 10.5) is not None
    assert relay.copy_of(ready(counter=9, stamp=10.2), 10.6) is None, \
        "its retransmission is the same READY: sent on once"
    assert relay.copy_of(ready(counter=11, team=("r1", "r2", "r4")), 10.6) is not None, \
        "a READY that changed is a new one"


def test_a_copy_vouches_for_its_sender_but_is_not_hearing_it():
    """r3 reads r1's READYs only as r2's copies: r1 is not declared failed while they
    come, and r3's heartbeat goes on saying it does not hear r1 (so copies go on)."""
    peers = Peers("r3", TEAM, 2.0)
    peers.liveness.expect_all(0.0, grace=0.0)
    for member in ("r1", "r2", "r4"):
        peers.heard(TeamMsg(sender=member, kind=HEARTBEAT), 1.0)
    for now in (2.0, 3.0, 4.0, 5.0):
        for member in ("r2", "r4"):
            peers.heard(TeamMsg(sender=member, kind=HEARTBEAT), now)
        peers.heard(ready(via="r2", stamp=now), now)
    assert "r1" not in peers.liveness.hears(5.0)
    assert not peers.liveness.lost("r1", 5.0), "r2's copies vouch for it"


def test_an_older_copy_does_not_undo_what_a_newer_ready_said():
    relay, _ = relay_at()
    assert not relay.stale(ready(counter=20, team=("r1", "r2", "r3", "r4")))
    assert relay.stale(ready(counter=12, team=("r1", "r2"), via="r4"))
    assert not relay.stale(ready(counter=25, via="r4")), "a newer copy counts"
    assert not relay.stale(replace(ready(counter=1), incarnation=4)), "a new start"


def test_a_copy_keeps_its_senders_counter_and_is_checked_per_relaying_teammate():
    key = b"team secret"
    r1, r2, r3 = Authenticator(key), Authenticator(key), Authenticator(key)
    direct = r1.sign(ready(counter=0))
    assert r3.check(direct) is None
    later = r1.sign(ready(counter=0, team=("r1", "r2", "r4")))
    assert r3.check(later) is None
    copy = r2.sign(replace(direct, via="r2", tag=b""))
    assert copy.counter == direct.counter, "the sender's counter orders its READYs"
    assert r3.check(copy) is None, "older than r1's last, but r2's first copy of r1's"
    assert r3.check(copy) == "replay"
    forged = replace(copy, via="r4")
    assert r3.check(forged) == "bad_tag", "who sent it on is signed too"


def test_only_a_teammates_ready_or_commit_may_say_it_was_sent_on():
    assert refusal(ready(via="r2"), TEAM) is None
    assert refusal(ready(via="r1"), TEAM) == "bad_fields", "by its own sender"
    assert refusal(ready(via="stranger"), TEAM) == "bad_fields"
    beat = TeamMsg(sender="r1", kind=HEARTBEAT, via="r2")
    assert refusal(beat, TEAM) == "bad_fields"


def crossed(seed):
    """The 4-robot sample where robot1 and robot4, and robot2 and robot3, do not hear
    each other at all from 5 to 65 s (both ways): every robot misses one teammate, and
    hears the other two, who hear it."""
    sim = Simulation(sample_plan(), ["robot1", "robot2", "robot3", "robot4"], seed=seed)
    for a, b in (("robot1", "robot4"), ("robot2", "robot3")):
        sim.cut(a, b, 5.0, 65.0)
        sim.cut(b, a, 5.0, 65.0)
    sim.run(until=3600)
    return sim


def test_a_team_whose_robots_each_miss_one_teammate_decides_together_through_the_others():
    """No robot gets every READY itself, and vouching keeps everyone: before, no
    barrier with the four completed until the cut ended (seeds 1 and 2: nothing decided
    from 8 to 62 s, and the plan ended at 128.5 and 116.5 s). Seed 3 is not here: its
    robots wait in move_to_destination for a fact that the knowledge bases, which do not
    send on, cannot carry across the cut."""
    for seed in (1, 2):
        sim = crossed(seed)
        during = [t for t in sim.lines(kind="DECISION") if 8.0 < t.time < 62.0]
        assert any(len(t.team) == 4 for t in during), f"seed {seed}: decided together"
        assert not [t for t in sim.lines(kind="FAILURE") if t.cause in causes.DECLARED_FAILED]
        assert all(r.halted is not None and r.halted.cause == causes.PLAN_FINISHED
                   for r in sim.robots.values())
        assert sum(r.engine.counters.sent.get("RELAYED", 0) for r in sim.robots.values())
