"""A roster: where each robot's team channel listens, for teams without a shared ROS master.

One line per robot, `robot: host:port` (`#` starts a comment), for example

    robot1: 10.0.0.11:7411
    robot2: 10.0.0.12:7411

Each robot's BITE.py listens on its own line's port and sends to the others' addresses.
With one master for the team no roster is needed: each BITE.py announces its address on
the master (bite.ros.link.udp). Why a file and not the master: a robot that runs its own
master (as teams over wireless do, so that no robot depends on another's) has nobody to
ask.
"""
from __future__ import annotations

import re
from typing import Dict, Iterable, Mapping, Tuple

Address = Tuple[str, int]
_LINE = re.compile(r"^\s*([A-Za-z_][\w/-]*)\s*:\s*(\[[0-9A-Fa-f:.]+\]|[\w.-]+):(\d+)\s*$")


class RosterError(ValueError):
    """A roster that cannot be used, said with its file, line and the fix."""


def parse_roster(text: str, path: str = "roster") -> Dict[str, Address]:
    """robot -> (host, port) of every line of `text`."""
    roster: Dict[str, Address] = {}
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        match = _LINE.match(line)
        if match is None:
            raise RosterError(f"{path}:{number}: '{line}' is not 'robot: host:port' "
                              "(for example 'robot1: 10.0.0.11:7411')")
        robot, host, port = match.group(1), match.group(2), int(match.group(3))
        if host.startswith("["):
            raise RosterError(f"{path}:{number}: '{robot}' has an IPv6 address; the "
                              "datagram team channel is IPv4: give an IPv4 address or a "
                              "host name")
        if not 0 < port < 65536:
            raise RosterError(f"{path}:{number}: port {port} of '{robot}' is not 1-65535")
        if robot in roster:
            raise RosterError(f"{path}:{number}: '{robot}' is listed twice; keep one line")
        roster[robot] = (host, port)
    return roster


def check_covers(roster: Dict[str, Address], team: Iterable[str], path: str) -> None:
    """Every member of `team` has an address in `roster`."""
    missing = [member for member in team if member not in roster]
    if missing:
        raise RosterError(f"{path}: no line for {', '.join(missing)}; add "
                          f"'{missing[0]}: host:port' for each robot of the team")


def read_roster(path: str, team: Iterable[str]) -> Dict[str, Address]:
    """The roster file at `path`, checked to name every member of `team`."""
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as error:
        raise RosterError(f"{path}: cannot read the roster ({error.strerror}); give "
                          "~roster the path of a file of 'robot: host:port' lines") from None
    roster = parse_roster(text, path)
    check_covers(roster, team, path)
    return roster


def parse_announced(announced: object, robot: str) -> Dict[str, Address]:
    """The addresses teammates announced on a shared master (`/bite/udp`: robot ->
    'host:port'), but this robot's own and what is not an address. Every robot announced
    is kept, not only the team: a knowledge base started without the team list still
    reaches the recipients of its facts."""
    found: Dict[str, Address] = {}
    if not isinstance(announced, Mapping):
        return found
    for member, where in announced.items():
        host, _, port = str(where).rpartition(":")
        if str(member) != robot and host and port.isdigit() and 0 < int(port) < 65536:
            found[str(member)] = (host, int(port))
    return found
