"""The failure detector's clocks alone, without a plan (bite.engine.liveness)."""
from bite.engine.liveness import DIVERGED, GROWTH_MOST, MEMORY, Liveness

TEAM = ("r1", "r2", "r3")


def test_a_teammate_is_silent_after_the_timeout_and_not_before_the_startup_grace():
    live = Liveness("r1", TEAM, failure_timeout=2.0)
    live.expect_all(0.0, grace=10.0)
    assert not live.silent("r2", 9.9) and live.silent("r2", 10.1)
    live.heard("r2", 10.0)
    assert not live.silent("r2", 12.0) and live.silent("r2", 12.1)
    assert live.silent_at("r2", 11.0) == 12.0


def test_it_hears_everyone_in_a_short_word_and_names_whom_it_hears_otherwise():
    live = Liveness("r2", TEAM, failure_timeout=2.0)
    for member in TEAM:
        live.heard(member, 5.0)
    assert live.hears(6.0) == ()
    live.heard("r1", 8.0)
    assert live.hears(8.0) == ("r2", "r1"), "r3 was last heard 3 s ago"


def test_its_own_pause_moves_every_clock_on():
    live = Liveness("r1", TEAM, failure_timeout=2.0)
    live.heard("r2", 1.0)
    live.at_barrier("r2", "next:a", 1.0)
    live.shift(30.0)                  # r1 itself was stopped for 30 s
    assert not live.silent("r2", 32.0)
    assert live.elsewhere("r2", "next:b", 31.0, (), 31.0 + DIVERGED * 2.0) is None


def test_a_heard_member_at_another_barrier_diverges_after_two_timeouts():
    live = Liveness("r1", TEAM, failure_timeout=2.0)
    for now in (1.0, 3.0, 5.0, 6.0):
        live.heard("r3", now)
        live.at_barrier("r3", "next:old", now)
    assert live.barrier_of("r3") == "next:old" and live.barrier_of("r2") is None
    assert live.elsewhere("r3", "next:new", 1.5, (), 5.0) is None, "not yet"
    assert live.elsewhere("r3", "next:new", 1.5, (), 5.6) == "next:old"
    assert live.elsewhere("r3", "next:new", 1.5, ("next:old",), 5.6) is None, \
        "behind, at a barrier this robot decided: it will be answered"
    assert live.elsewhere("r3", "next:old", 1.5, (), 9.0) is None, "it is here"
    assert live.elsewhere("r3", "next:new", 6.5, (), 20.0) is None, \
        "not heard since this robot came to the barrier"


def test_a_silence_taken_for_a_death_makes_the_next_one_wait_twice_as_long():
    """A lossy link's stall: r2 is silent 3 s and heard again. Its timeout is now 6 s,
    so the next stall of 3 s is not a death; a longer one still is."""
    live = Liveness("r1", TEAM, failure_timeout=2.0)
    live.heard("r2", 10.0)
    assert live.silent("r2", 12.1)
    live.heard("r2", 13.0)
    assert live.timeout_of("r2", 13.0) == 6.0 and live.timeout_of("r3", 13.0) == 2.0
    assert not live.silent("r2", 16.0) and live.silent("r2", 19.1)
    assert live.silent_at("r2", 14.0) == 19.0


def test_a_silence_shorter_than_the_timeout_changes_nothing():
    live = Liveness("r1", TEAM, failure_timeout=2.0)
    for now in (1.0, 2.9, 4.8):
        live.heard("r2", now)
    assert live.timeout_of("r2", 5.0) == 2.0


def test_the_grown_timeout_has_a_ceiling_and_is_forgotten_after_the_memory():
    live = Liveness("r1", TEAM, failure_timeout=2.0)
    live.heard("r2", 0.0)
    live.heard("r2", 100.0)            # 100 s of silence, then heard again
    assert live.timeout_of("r2", 100.0) == GROWTH_MOST * 2.0
    assert live.timeout_of("r2", 100.0 + MEMORY * 2.0 - 0.1) == GROWTH_MOST * 2.0
    assert live.timeout_of("r2", 100.0 + MEMORY * 2.0) == 2.0, "the link is good again"


def test_a_restart_is_a_death_and_grows_nothing():
    live = Liveness("r1", TEAM, failure_timeout=2.0)
    live.heard("r2", 0.0)
    live.heard("r2", 9.0)
    live.restarted("r2")
    assert live.timeout_of("r2", 9.0) == 2.0


def test_its_own_pause_is_not_a_teammates_stall():
    live = Liveness("r1", TEAM, failure_timeout=2.0)
    live.heard("r2", 1.0)
    live.shift(30.0)                  # r1 was stopped: what r2 sent waits in its buffers
    live.heard("r2", 31.5)
    assert live.timeout_of("r2", 31.5) == 2.0
