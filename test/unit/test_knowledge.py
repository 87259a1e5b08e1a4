"""Fact versions and the FUSE policies."""
from hypothesis import given, strategies as st

from bite.knowledge.facts import Fact, KnowledgeStore, Latest, Priority, TrustAll, make_policy


def test_unknown_key_reads_false_and_conditions_need_the_string_true():
    store = KnowledgeStore()
    assert store.value("Nothing") == "False" and not store.holds("Nothing")
    store.write("r1", "K", "true")
    assert not store.holds("K")
    store.write("r1", "K", "True")
    assert store.holds("K")


def test_repeating_a_value_is_a_new_version():
    store = KnowledgeStore()
    a = store.write("r1", "EnemyFound", "r1")
    b = store.write("r1", "EnemyFound", "r1")
    assert a != b and a.ident != b.ident and b.clock > a.clock


def test_a_version_is_taken_once():
    store = KnowledgeStore()
    fact = Fact(5, "r2", "K", "v")
    assert store.fuse(fact) and not store.fuse(fact)
    assert store.clock == 5


facts = st.lists(st.builds(Fact, st.integers(1, 50), st.sampled_from(["r1", "r2", "r3"]),
                           st.sampled_from(["A", "B"]), st.sampled_from(["True", "False", "x"])),
                 max_size=30, unique_by=lambda f: (f.origin, f.clock))


@given(facts, st.randoms())
def test_latest_converges_whatever_the_order(versions, rnd):
    one, two = KnowledgeStore(Latest()), KnowledgeStore(Latest())
    shuffled = list(versions)
    rnd.shuffle(shuffled)
    one.fuse_all(versions)
    two.fuse_all(shuffled)
    assert one.snapshot() == two.snapshot()


@given(facts, st.randoms())
def test_priority_converges_whatever_the_order(versions, rnd):
    one, two = KnowledgeStore(Priority(["r2", "r1"])), KnowledgeStore(Priority(["r2", "r1"]))
    shuffled = list(versions)
    rnd.shuffle(shuffled)
    one.fuse_all(versions)
    two.fuse_all(shuffled)
    assert one.snapshot() == two.snapshot()


def test_priority_prefers_the_higher_ranked_robot():
    store = KnowledgeStore(Priority(["boss", "worker"]))
    store.fuse(Fact(1, "boss", "Goal", "north"))
    store.fuse(Fact(9, "worker", "Goal", "south"))
    assert store.value("Goal") == "north"
    store.fuse(Fact(10, "boss", "Goal", "east"))
    assert store.value("Goal") == "east"


def test_trust_all_believes_the_last_arrival():
    store = KnowledgeStore(TrustAll())
    store.fuse(Fact(9, "r1", "K", "new"))
    store.fuse(Fact(2, "r2", "K", "old"))
    assert store.value("K") == "old"


def test_make_policy_names():
    assert make_policy("latest").name == "latest"
    assert make_policy("priority", ["a"]).name == "priority"
    import pytest
    with pytest.raises(ValueError, match="unknown FUSE policy"):
        make_policy("majority")
