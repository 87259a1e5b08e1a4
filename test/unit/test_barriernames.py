"""Barrier names (bite.team.barriernames): what a robot builds it can read back, and a name
that a teammate (or anything on the team topic) sends is a merge only when it is one."""
from bite.team.barriernames import (EXPAND, NEXT, ROOT, Merge, at_root, barrier_name, kind_of,
                               merge_prefix, merge_subject, parse_merge, repair_subject)


def test_a_merge_name_reads_back_as_the_merge_it_names():
    entry = "3f2a9c01bb7e"
    name = barrier_name(EXPAND, merge_subject(entry, 4))
    assert parse_merge(name) == Merge(EXPAND, entry, 4)
    assert name.startswith(merge_prefix(EXPAND, entry)) and kind_of(name) == EXPAND
    root = barrier_name(NEXT, merge_subject(ROOT, 2))
    assert parse_merge(root) == Merge(NEXT, ROOT, 2) and at_root(merge_subject(ROOT, 2))
    assert not at_root(merge_subject(entry, 2))


def test_other_names_are_not_merges():
    entry = "3f2a9c01bb7e"
    for name in (barrier_name(EXPAND, entry), barrier_name(NEXT, entry),
                 barrier_name(EXPAND, repair_subject(entry, "robot2")),
                 barrier_name(NEXT, merge_subject(entry, 1)),      # a vote is not a merge
                 barrier_name(EXPAND, merge_subject(ROOT, 1)),     # nor the root expanded
                 f"expand:{entry}.x", "expand:", "", "garbage", f"{entry}.3"):
        assert parse_merge(name) is None, name


def test_a_repair_subject_is_the_same_for_every_robot_and_differs_per_member():
    assert repair_subject("e1", "robot2") == repair_subject("e1", "robot2")
    assert repair_subject("e1", "robot2") != repair_subject("e1", "robot3")
