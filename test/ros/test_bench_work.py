"""bench/exchange.py's per-message work (`bench.py exchange --work`): the floor's messages
are of the shape BITE's checks accept, so `convert` measures the path a real team
message takes and not the cheaper refusal of a malformed one; `spin:US` costs the
receiving thread at least that much CPU."""
import os
import sys
import time

import pytest

from bite.ros.convert import team_from_ros
from bite.team.validate import refusal

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
import exchange  # noqa: E402

TEAM = [f"robot{i}" for i in range(1, 9)]


def test_the_floors_messages_pass_bites_checks():
    members = frozenset(TEAM) | {"driver"}
    for kind, sender, team in (("READY", "robot3", TEAM), ("FACT", "driver", [])):
        msg = exchange._message(kind, sender, "round:4", team)
        assert refusal(team_from_ros(msg), members) is None, kind


def test_convert_work_reports_a_refused_message(capsys):
    convert = exchange.per_message_work("convert", "robot1", 8)
    convert(exchange._message("READY", "robot3", "no-colon", TEAM))
    assert "missing_barrier" in capsys.readouterr().err


def test_convert_work_leaves_the_peers_own_message_as_bites_channel_does(capsys):
    convert = exchange.per_message_work("convert", "robot3", 8)
    convert(exchange._message("READY", "robot3", "no-colon", TEAM))
    assert capsys.readouterr().err == ""


def test_spin_work_costs_at_least_its_microseconds_of_cpu():
    spin = exchange.per_message_work("spin:2000", "robot1", 8)
    began = time.thread_time()
    spin(None)
    assert time.thread_time() - began >= 0.002


def test_no_work_and_unknown_work():
    assert exchange.per_message_work("", "robot1", 8) is None
    with pytest.raises(SystemExit, match="convert or spin"):
        exchange.per_message_work("sleep", "robot1", 8)


def test_the_floor_over_datagrams_sends_each_message_to_each_other_peer_as_one_frame():
    """`bench.py exchange --transport udp`: what one peer publishes reaches every other
    peer's socket whole, in BITE's frame, and never its own."""
    from bite.team.datagrams import MAGIC, MAX_FRAME
    ports = exchange._free_udp_ports(TEAM[:3])
    peers = {r: exchange._Datagrams(r, ports) for r in TEAM[:3]}
    ready = exchange._message("READY", "robot1", "round:4", TEAM[:3])
    assert len(exchange._datagrams_of(ready, 0)) == 1
    assert len(exchange._datagrams_of(ready, 0)[0]) <= MAX_FRAME
    assert exchange._datagrams_of(ready, 0)[0].startswith(MAGIC)
    peers["robot1"].publish(ready)
    for robot in ("robot2", "robot3"):
        got = peers[robot].receive(10.0)
        assert got is not None and (got.kind, got.sender, got.barrier) == \
            ("READY", "robot1", "round:4") and list(got.team) == TEAM[:3]
    assert peers["robot1"].receive(0.0) is None
    for peer in peers.values():
        peer.sock.close()
    assert exchange._ports_argument("robot1=7001,robot2=7002") == \
        {"robot1": 7001, "robot2": 7002}
    assert exchange._ports_argument("-") == {}
