"""The standard allocation/vote methods: the sample's semantics, order independence."""
from hypothesis import given, strategies as st

from bite import protocols
TEAM = ["robot3", "robot1", "robot2"]


def test_allocate_all_gives_everyone_the_first_node():
    for robot in TEAM:
        got = protocols.allocate_all(["move"], TEAM, robot)
        assert got == protocols.Assignment("move", ("robot1", "robot2", "robot3"))


def test_allocate_separate_first_robot_alone():
    nodes = ["wait_for_information", "search_enemy"]
    assert protocols.allocate_separate(nodes, TEAM, "robot1") == protocols.Assignment(
        "wait_for_information", ("robot1",))
    for robot in ("robot2", "robot3"):
        assert protocols.allocate_separate(nodes, TEAM, robot) == protocols.Assignment(
            "search_enemy", ("robot2", "robot3"))


def test_allocate_half_left_and_right():
    team = [f"r{i}" for i in range(5)]
    left = [protocols.allocate_half(["side"], team, r) for r in team]
    assert [a.params for a in left] == ["left", "left", "right", "right", "right"]
    assert left[0].team == ("r0", "r1") and left[4].team == ("r2", "r3", "r4")
    assert protocols.allocate_half(["side"], ["solo"], "solo").params == "left"


def test_vote_picks_the_first_candidate():
    assert protocols.vote(["attack", "initialize"], TEAM, "robot2").node == "attack"


def test_errors_are_protocol_errors():
    import pytest
    with pytest.raises(protocols.ProtocolError):
        protocols.allocate_all([], TEAM, "robot1")
    with pytest.raises(protocols.ProtocolError):
        protocols.vote(["a"], TEAM, "stranger")


@given(st.lists(st.sampled_from([f"r{i}" for i in range(9)]), min_size=1, max_size=9,
                unique=True), st.randoms())
def test_team_order_never_changes_an_answer(team, rnd):
    shuffled = list(team)
    rnd.shuffle(shuffled)
    for name, fn in protocols.ALLOCATE_METHODS.items():
        for robot in team:
            assert fn(["a", "b"], team, robot) == fn(["a", "b"], shuffled, robot), name


@given(st.lists(st.sampled_from([f"r{i}" for i in range(9)]), min_size=1, max_size=9,
                unique=True))
def test_every_robot_is_in_exactly_the_team_it_is_given(team):
    for fn in protocols.ALLOCATE_METHODS.values():
        answers = {r: fn(["a", "b"], team, r) for r in team}
        for robot, got in answers.items():
            assert robot in got.team
            for member in got.team:
                assert answers[member] == got


def test_split_params():
    assert protocols.split_params("") == ()
    assert protocols.split_params("left") == ("left",)
    assert protocols.split_params(" a, b ,") == ("a", "b")
