"""What a robot remembers of barriers it is not at, alone without a plan (bite.engine.barrierbook)."""
from bite.engine.barrierbook import BarrierBook, Outcome
from bite.knowledge.facts import Fact

DONE = Outcome(("r1", "r2"), ("attack",), (Fact(3, "r1", "Attack", "True"),))


def test_a_completed_barrier_is_known_and_a_late_ready_answered_once_per_retry():
    book = BarrierBook(limit=8)
    book.complete("next:a", DONE)
    assert "next:a" in book and book.outcome("next:a") == DONE
    assert "next:b" not in book and book.outcome("next:b") is None
    assert book.answer_due("next:a", "r2", 1.0, retry=0.2)
    assert not book.answer_due("next:a", "r2", 1.1, retry=0.2), "a copy of the same READY"
    assert book.answer_due("next:a", "r3", 1.1, retry=0.2), "another teammate"
    assert book.answer_due("next:a", "r2", 1.3, retry=0.2), "asked again later"


def test_readies_and_a_commit_ahead_of_this_robot_wait_for_it_and_are_taken_once():
    book = BarrierBook(limit=8)
    book.early_ready("expand:x", "r2", (), ("a",), ("r1", "r2"))
    book.early_ready("expand:x", "r2", (Fact(1, "r2", "k", "v"),), ("b",), ("r2",))
    assert book.has_early("expand:x")
    early = book.take_early("expand:x")
    assert early.readies == {"r2": ()} and early.nodes == {"r2": ("a",)}, "the first READY"
    assert early.counts == {"r2": ("r2",)}, "whom it counts: the latest word"
    assert book.take_early("expand:x") is None
    book.early_commit("expand:x", DONE)
    assert book.take_early_commit("expand:x") == DONE
    assert book.take_early_commit("expand:x") is None


def test_it_keeps_the_latest_barriers_only():
    book = BarrierBook(limit=3)
    for i in range(10):
        book.complete(f"next:{i}", DONE)
        book.early_ready(f"expand:{i}", "r2", (), (), ())
        book.answer_due(f"next:{i}", "r2", float(i), retry=0.2)
    assert [i for i in range(10) if f"next:{i}" in book] == [7, 8, 9]
    assert [i for i in range(10) if book.has_early(f"expand:{i}")] == [7, 8, 9]
    assert book.answer_due("next:0", "r2", 0.1, retry=0.2), "its answer time forgotten"
    assert not book.answer_due("next:9", "r2", 9.1, retry=0.2), "the latest kept"
