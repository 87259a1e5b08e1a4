"""The engine stepped by hand: barriers, stops, halts and method errors."""
import pytest

from bite.team import causes
from bite.engine import Engine, EngineConfig
from bite.knowledge.facts import Fact
from bite.team.messages import (COMMIT, READY, CallAllocate, CallVote, EngineEvent, Halt, Inform,
                           Send, StartEntry, StopEntry, TeamMsg)
from helpers import sample_plan

PLAN = sample_plan()
TEAM = ("r1", "r2")


def of(actions, kind):
    return [a for a in actions if isinstance(a, kind)]


def ready_of(actions):
    return [a.msg for a in of(actions, Send) if a.msg.kind == READY]


def started(engine, robot="r1"):
    """r1's engine after the root expansion with r2 answering."""
    out = engine.start(0.0)
    mine = ready_of(out)[0]
    peer = TeamMsg(sender="r2", kind=READY, barrier=mine.barrier, team=TEAM)
    out = engine.on_message(peer, 0.01)
    call = of(out, CallAllocate)[0]
    assert call.method == "allocate_all" and call.nodes == ("move_to_destination",)
    out = engine.on_allocate_answer(call.request, "move_to_destination", TEAM, "", 0.02)
    return out


def test_root_expansion_waits_for_the_team_then_starts_both_entries():
    engine = Engine("r1", PLAN, TEAM)
    out = engine.start(0.0)
    assert not of(out, CallAllocate), "no allocation before r2 is at the barrier"
    assert ready_of(out)[0].barrier.startswith("expand:")
    out = started(Engine("r1", PLAN, TEAM))
    assert [a.entry.node for a in of(out, StartEntry)] == ["initialize",
                                                           "move_to_destination"]


def test_a_ready_of_another_barrier_does_not_count():
    engine = Engine("r1", PLAN, TEAM)
    engine.start(0.0)
    stray = TeamMsg(sender="r2", kind=READY, barrier="expand:0123456789ab", team=TEAM)
    assert not of(engine.on_message(stray, 0.01), CallAllocate)
    assert engine.waiting_for() == ("r2",)


def test_termination_stops_popped_entries_at_once_then_votes():
    engine = Engine("r1", PLAN, TEAM)
    started(engine)
    out = engine.on_fact(Fact(10, "r2", "AllRobotsReachedDestination", "True"), 1.0)
    stops = [a.entry.node for a in of(out, StopEntry)]
    assert stops == ["move_to_destination"], "only the terminated entry is stopped"
    mine = ready_of(out)[0]
    assert mine.barrier.startswith("next:")
    assert any(f.key == "AllRobotsReachedDestination" for f in mine.facts), "INFORM"
    out = engine.on_message(TeamMsg(sender="r2", kind=READY, barrier=mine.barrier,
                                    team=TEAM), 1.1)
    vote = of(out, CallVote)[0]
    assert vote.nodes == ("patrol",) and vote.team == TEAM


def test_a_late_member_gets_a_commit_and_adopts_it():
    engine = Engine("r1", PLAN, TEAM)
    started(engine)
    first_barrier = "expand:" + engine.stack[0].ident
    late = TeamMsg(sender="r2", kind=READY, barrier=first_barrier, team=TEAM)
    commits = [a.msg for a in of(engine.on_message(late, 0.5), Send)
               if a.msg.kind == COMMIT]
    assert commits and commits[0].nodes == ("move_to_destination",)
    other = Engine("r2", PLAN, TEAM)
    other.start(0.0)
    out = other.on_message(commits[0], 0.6)
    assert of(out, CallAllocate), "r2 decides from r1's COMMIT"


def test_no_follower_and_empty_stack_halts_and_stops_everything():
    engine = Engine("r1", PLAN, ("r1",))
    out = engine.start(0.0)
    call = of(out, CallAllocate)[0]
    engine.on_allocate_answer(call.request, "move_to_destination", ("r1",), "", 0.1)
    engine.on_fact(Fact(3, "r1", "AllRobotsReachedDestination", "True"), 0.2)
    out = engine.on_fact(Fact(4, "r1", "Attack", "True"), 0.3)
    vote = of(out, CallVote)[0]
    out = engine.on_vote_answer(vote.request, "attack", "", 0.4)
    call = of(out, CallAllocate)[0]
    out = engine.on_allocate_answer(call.request, "attack_from_side", ("r1",), "left", 0.5)
    assert {a.entry.node for a in of(out, StartEntry)} == {"attack", "attack_from_side"}
    out = engine.on_fact(Fact(9, "r1", "EnemyDestroyed", "True"), 0.6)
    assert of(out, Halt) == [Halt(True, "plan finished", causes.PLAN_FINISHED)]
    assert {a.entry.node for a in of(out, StopEntry)} == {"attack", "attack_from_side"}
    assert engine.running == {}


def test_a_bad_allocation_answer_halts_with_an_error():
    engine = Engine("r1", PLAN, ("r1",))
    call = of(engine.start(0.0), CallAllocate)[0]
    out = engine.on_allocate_answer(call.request, "patrol", ("r1",), "", 0.1)
    halts = of(out, Halt)
    assert halts and not halts[0].ok and "not one of" in halts[0].reason


def test_a_missing_service_is_an_error_not_a_hang():
    engine = Engine("r1", PLAN, ("r1",))
    call = of(engine.start(0.0), CallAllocate)[0]
    out = engine.on_method_error(call.request, "allocate service /r1/allocate_all failed", 1)
    assert not of(out, Halt)[0].ok


def test_a_crashing_behaviour_is_restarted_then_given_up():
    engine = Engine("r1", PLAN, ("r1",), EngineConfig(max_restarts=1))
    call = of(engine.start(0.0), CallAllocate)[0]
    engine.on_allocate_answer(call.request, "move_to_destination", ("r1",), "", 0.1)
    ident = engine.stack[-1].ident
    first = engine.on_behavior_exit(ident, 1, 1.0)
    assert of(first, StartEntry) and \
        of(first, EngineEvent)[0].cause == causes.BEHAVIOUR_CRASHED
    second = engine.on_behavior_exit(ident, 1, 2.0)
    assert not of(second, StartEntry) and \
        of(second, EngineEvent)[0].cause == causes.BEHAVIOUR_GAVE_UP


def test_a_silent_teammate_is_declared_failed_and_not_waited_for():
    config = EngineConfig(failure_timeout=2.0, startup_grace=2.0)
    engine = Engine("r1", PLAN, TEAM, config)
    engine.start(0.0)
    out = []
    for step in range(1, 26):            # ticked as the shell does, at every deadline
        out += engine.on_tick(step / 10)
    failures = [a for a in of(out, EngineEvent) if a.kind == "FAILURE"]
    assert failures and failures[0].team == ("r2",) and \
        failures[0].cause == causes.ROBOT_SILENT
    assert of(out, CallAllocate), "the barrier completes with the survivor"


def test_a_teammate_whose_knowledge_base_alone_is_heard_is_declared_failed():
    # r2's BITE.py died; its knowledge base lives on and sends a DIGEST every second (for
    # its last update, which no ACK reaches now that nothing relays them to it)
    config = EngineConfig(failure_timeout=2.0, startup_grace=2.0)
    engine = Engine("r1", PLAN, TEAM, config)
    started(engine)
    engine.on_message(heartbeat("r2", TEAM, 0.5), 0.5)
    out = []
    for step in range(6, 60):
        now = step / 10
        if step % 10 == 0:
            out += engine.on_message(TeamMsg(sender="r2", kind="DIGEST", recipients=("r1",),
                                             seqs=(0,)), now)
        out += engine.on_tick(now)
    failures = [a for a in of(out, EngineEvent) if a.kind == "FAILURE"]
    assert [a.team for a in failures] == [("r2",)] and \
        failures[0].cause == causes.ROBOT_SILENT


def heartbeat(sender, view, at):
    return TeamMsg(sender=sender, kind="HEARTBEAT", team=view, nodes=("MONITORING",),
                   counter=int(at * 1000))


def test_a_robot_that_was_itself_stopped_does_not_declare_its_team_failed():
    config = EngineConfig(failure_timeout=2.0, startup_grace=2.0)
    engine = Engine("r1", PLAN, TEAM, config)
    started(engine)
    engine.on_message(heartbeat("r2", TEAM, 0.5), 0.5)
    out = engine.on_tick(6.0)            # r1 did not run from 0.5 s to 6 s (SIGSTOP)
    assert [a for a in of(out, EngineEvent) if a.kind == "FAILURE"] == []
    out = engine.on_message(heartbeat("r2", TEAM, 5.9), 6.01)   # what r2 sent meanwhile
    assert not of(out, Halt) and engine.failed == set()
    out = []
    for step in range(61, 90):           # and silence from then on is r2's
        out += engine.on_tick(step / 10)
    assert [a.team for a in of(out, EngineEvent) if a.kind == "FAILURE"] == [("r2",)]


def test_a_robot_its_teammates_declared_failed_goes_on_and_waits_to_be_readmitted():
    engine = Engine("r1", PLAN, TEAM, EngineConfig(failure_timeout=2.0))
    started(engine)
    out = engine.on_message(heartbeat("r2", ("r2",), 3.0), 3.0)
    assert not of(out, Halt) and not of(out, StopEntry)
    assert engine.declared_me == {"r2"} and engine.phase == "MONITORING"
    engine.on_message(heartbeat("r2", (), 3.2), 3.2)
    assert engine.declared_me == set()


def silent_then_heard(heard):
    """r1 declares r2 failed for silence, then hears a heartbeat of r2 that says whom
    r2 hears."""
    config = EngineConfig(failure_timeout=2.0, startup_grace=2.0)
    engine = Engine("r1", PLAN, TEAM, config)
    started(engine)
    engine.on_message(heartbeat("r2", (), 0.5), 0.5)
    out = []
    for step in range(6, 40):
        out += engine.on_tick(step / 10)
    assert [a.team for a in of(out, EngineEvent) if a.kind == "FAILURE"] == [("r2",)]
    beat = TeamMsg(sender="r2", kind="HEARTBEAT", nodes=("MONITORING",), counter=4000,
                   heard=heard, incarnation=1, stack=())
    return engine, engine.on_message(beat, 4.0)


def test_a_robot_declared_failed_is_readmitted_when_it_is_heard_and_hears_again():
    engine, out = silent_then_heard(())
    [readmit] = [e for e in of(out, EngineEvent) if e.kind == "READMIT"]
    assert readmit.team == ("r2",) and engine.failed == set() and engine.readmitted == 1


def test_a_robot_heard_that_does_not_hear_its_declarer_stays_out():
    """A one-way link: r1 hears r2, r2 does not hear r1. Counting r2 again would make r1
    wait at barriers for a robot that never gets its READYs."""
    engine, out = silent_then_heard(("r2",))
    assert [e for e in of(out, EngineEvent) if e.kind == "READMIT"] == []
    assert engine.failed == {"r2"} and engine.counters.dropped["from_failed"] == 1


def test_foreign_senders_are_counted_and_ignored():
    engine = Engine("r1", PLAN, TEAM)
    engine.start(0.0)
    assert engine.on_message(TeamMsg(sender="mallory", kind=READY, barrier="x:y"), 0.1) == []
    assert engine.counters.dropped == {"foreign_sender": 1}


def test_a_fact_message_addressed_here_ends_an_entry_without_the_knowledge_base():
    engine = Engine("r1", PLAN, TEAM)
    started(engine)
    done = Fact(10, "r2", "AllRobotsReachedDestination", "True")
    others = TeamMsg(sender="r2", kind="FACT", recipients=("r3",), seqs=(1,),
                     facts=(done,))
    assert not of(engine.on_message(others, 1.0), StopEntry), "not addressed to r1"
    mine = TeamMsg(sender="r2", kind="FACT", recipients=("r1",), seqs=(1,), facts=(done,))
    out = engine.on_message(mine, 1.0)
    assert [a.entry.node for a in of(out, StopEntry)] == ["move_to_destination"]
    assert ready_of(out)[0].barrier.startswith("next:")
    assert not of(engine.on_fact(done, 1.01), Send), "the knowledge base's copy is a no-op"


def test_the_new_stack_is_announced_soon_after_settling_not_in_the_decision_batch():
    config = EngineConfig(heartbeat_period=0.5, stack_announce_delay=0.1)
    engine = Engine("r1", PLAN, TEAM, config)
    out = started(engine)
    assert of(out, StartEntry) and not [a for a in of(out, Send)
                                        if a.msg.kind == "HEARTBEAT"]
    assert engine.next_deadline() <= 0.02 + 0.1 + 1e-9
    beat = [a.msg for a in of(engine.on_tick(0.13), Send) if a.msg.kind == "HEARTBEAT"]
    assert len(beat) == 1 and len(beat[0].stack) == 2, "both new entries announced"


def answer_methods(engine, actions, now, limit=60):
    """Answer every allocate and vote call with its first node, as the sample's methods
    would for a team of one; the nodes decided, in order, and whether it halted."""
    decided, halts = [], []
    pending = list(actions)
    while pending and len(decided) < limit:
        action = pending.pop(0)
        if isinstance(action, CallAllocate):
            decided.append(action.nodes[0])
            pending += engine.on_allocate_answer(action.request, action.nodes[0],
                                                 action.team, "", now)
        elif isinstance(action, CallVote):
            decided.append(action.nodes[0])
            pending += engine.on_vote_answer(action.request, action.nodes[0], "", now)
        elif isinstance(action, Halt):
            halts.append(action)
    return decided, halts


def test_facts_that_end_every_follower_at_once_do_not_make_the_team_vote_forever():
    """Attack, EnemyDestroyed and the odd count all true (two parts merged, one in the
    attack, one past it): initialize ends at once (Attack), attack too (EnemyDestroyed),
    initialize follows attack (odd)... The original would go round with no time in
    between for ever; after one entry that ended as it began, the vote leaves out the
    followers that would end at once too, and the plan ends."""
    engine = Engine("r1", PLAN, ("r1",))
    decided, _ = answer_methods(engine, engine.start(0.0), 0.0)
    assert decided == ["move_to_destination"]
    out = []
    for clock, key in enumerate(("OddNumberOfEnemiesDestroyed", "EnemyDestroyed",
                                 "Attack"), start=10):
        out += engine.on_fact(Fact(clock, "r1", key, "True"), 1.0)
    decided, halts = answer_methods(engine, out, 1.0)
    assert decided[0] == "attack", "the attack is chosen, as before (and ends at once)"
    assert "initialize" not in decided, "not initialize again: it would end at once"
    assert [h.cause for h in halts] == [causes.PLAN_FINISHED]


def test_a_follower_that_ends_at_once_is_still_chosen_the_first_time():
    """The guard needs an entry that ended as it began: the first such choice is the
    original's (a junction node whose termination already holds is run and ends)."""
    engine = Engine("r1", PLAN, ("r1",))
    answer_methods(engine, engine.start(0.0), 0.0)
    out = engine.on_fact(Fact(10, "r1", "EnemyDestroyed", "True"), 1.0)
    out += engine.on_fact(Fact(11, "r1", "Attack", "True"), 1.0)
    decided, halts = answer_methods(engine, out, 1.0)
    assert decided[0] == "attack", "chosen though EnemyDestroyed already ends it"
    assert [h.cause for h in halts] == [causes.PLAN_FINISHED], "then no follower (odd false)"


def test_a_config_that_cannot_work_is_refused_with_what_to_change():
    with pytest.raises(ValueError, match="heartbeat_period .* less than half of "
                                         "failure_timeout"):
        EngineConfig(heartbeat_period=1.0, failure_timeout=2.0)
    with pytest.raises(ValueError, match="failure_timeout must be more than 0"):
        EngineConfig(failure_timeout=0.0)
    with pytest.raises(ValueError, match="max_restarts must not be negative"):
        EngineConfig(max_restarts=-1)
    assert EngineConfig(heartbeat_period=0.9, failure_timeout=2.0).failure_timeout == 2.0


def test_a_ready_from_a_non_member_still_tells_the_knowledge_base_its_new_facts():
    """r3 is in the team but not in the sub-team deciding at this barrier: its READY is
    not counted there, but the condition facts it brings are new knowledge, which the
    knowledge base must hear (an Inform) like those of any other READY."""
    team = ("r1", "r2", "r3")
    engine = Engine("r1", PLAN, team)
    mine = ready_of(engine.start(0.0))[0]
    for peer in ("r2", "r3"):
        out = engine.on_message(TeamMsg(sender=peer, kind=READY, barrier=mine.barrier,
                                        team=team), 0.01)
    call = of(out, CallAllocate)[0]
    engine.on_allocate_answer(call.request, "move_to_destination", ("r1", "r2"), "", 0.02)
    out = engine.on_fact(Fact(1, "r1", "AllRobotsReachedDestination", "True"), 0.1)
    vote = ready_of(out)[0]
    assert vote.barrier.startswith("next:") and vote.team == ("r1", "r2")
    news = Fact(5, "r3", "OddNumberOfEnemiesDestroyed", "True")
    out = engine.on_message(TeamMsg(sender="r3", kind=READY, barrier=vote.barrier,
                                    team=team, facts=(news,)), 0.2)
    assert [a.facts for a in of(out, Inform)] == [(news,)], out
    assert engine.counters.dropped.get("not_a_member") == 1
