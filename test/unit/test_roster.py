"""Rosters (bite.team.roster): where each robot's datagram team channel listens, for teams
with a master per robot; a line that cannot be used is named with its file and line."""
import pytest

from bite.team.roster import RosterError, parse_announced, parse_roster, read_roster


def test_a_roster_names_each_robot_s_host_and_port():
    text = """# the team over two hosts
robot1: 10.0.0.11:7411
robot2 : host-b.local:7412   # on host b
"""
    assert parse_roster(text) == {"robot1": ("10.0.0.11", 7411),
                                  "robot2": ("host-b.local", 7412)}


@pytest.mark.parametrize("text, said", [
    ("robot1 10.0.0.1:7411", "team.roster:1: 'robot1 10.0.0.1:7411' is not 'robot: host:port'"),
    ("robot1: 10.0.0.1", "is not 'robot: host:port'"),
    ("robot1: 10.0.0.1:70000", "team.roster:1: port 70000 of 'robot1' is not 1-65535"),
    ("robot1: a:1\nrobot1: b:2", "team.roster:2: 'robot1' is listed twice"),
    ("robot3: [fd00::3]:7413", "team.roster:1: 'robot3' has an IPv6 address"),
])
def test_a_line_that_cannot_be_used_is_named(text, said):
    with pytest.raises(RosterError) as error:
        parse_roster(text, "team.roster")
    assert said in str(error.value)


def test_every_member_of_the_team_needs_a_line(tmp_path):
    path = tmp_path / "team.roster"
    path.write_text("robot1: 127.0.0.1:7411\n")
    with pytest.raises(RosterError, match="no line for robot2, robot3; add 'robot2: host:port'"):
        read_roster(str(path), ("robot1", "robot2", "robot3"))
    with pytest.raises(RosterError, match="cannot read the roster"):
        read_roster(str(tmp_path / "missing"), ("robot1",))


def test_announced_addresses_are_every_other_robot_s_that_is_an_address():
    announced = {"robot1": "10.0.0.11:40001", "robot2": "10.0.0.12:40002",
                 "robot3": "no port", "robot4": "host:0"}
    assert parse_announced(announced, "robot1") == {"robot2": ("10.0.0.12", 40002)}
    assert parse_announced("not a mapping", "robot1") == {}
