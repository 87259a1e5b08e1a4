"""Socket options for the TCP connections of bite's processes: set once on each.

Two sets of options:

- `team_link()`, on every TCP socket a bite process opens or accepts (BITE.py,
  KnowledgeBase.py, the behaviour processes, the service nodes, bite_mission), once
  `tune_this_process()` ran: a lost segment, or SYN, is sent again within a second, not
  after a timeout that doubles up to two minutes. At 30 % loss each way across a link, one
  robot's 5 messages a second arrived 5.8 s late at the median with Linux's defaults
  (39.6 s at worst); with linear timeouts for a thin stream and retransmission timeouts
  capped at 1 s, 0.2 s (4.3 s at worst): bench/netns_stalls.py, docs/failures.md ("On a
  lossy link"). That is the team topic, and also every call to the master across the link
  (registering a node, a topic, a service: each its own connection), which with the
  kernel's defaults held a robot's start for minutes. How long a connection is given
  before it is given up stays the kernel's: 15 minutes unacknowledged (at one try a
  second, the kernel's 15 retries would end it after a 15 s outage: so they did, and
  still do when this host's own network device is down, measured) and about 2 minutes
  of SYNs.
- `send_timeout(seconds)`, for the node's own topics (bite.ros.link.writer), set by a
  `ConnectionTuner` on each new connection of a publisher before it is written to: a write
  to a subscriber that stopped reading fails instead of blocking every publication.

rospy gives no hook for its sockets' options beyond TCP_NODELAY, so the process's socket
class is replaced by one that sets them as it is made; sockets of other kinds (UDP, Unix)
are left alone, as is every process that is not bite's.
"""
from __future__ import annotations

import errno
import os
import socket
import struct
import weakref
from typing import Any, List, Optional, Set, Tuple

Option = Tuple[int, int, bytes]   # (level, option name, value) for setsockopt

# linux/tcp.h. Linear timeouts for thin streams (fewer than 4 segments in flight): the
# first 6 retransmissions wait one retransmission timeout each instead of doubling it
# (since Linux 2.6.34). The most a retransmission timeout may grow to, in ms (since
# Linux 6.15; 1000 is the least it accepts): older kernels refuse it, and keep theirs.
TCP_THIN_LINEAR_TIMEOUTS = 16
TCP_RTO_MAX_MS = 44
RTO_MAX_MS = 1000
# the kernel's patience kept at one try a second: 15 minutes of unacknowledged data
# (Linux's tcp_retries2 of 15 doubling tries is about 924 s), and 127 SYNs (its 6
# doubling ones take 127 s; 127 is the most TCP_SYNCNT takes)
USER_TIMEOUT_MS = 900_000
SYN_COUNT = 127


def send_timeout(seconds: float) -> List[Option]:
    return [(socket.SOL_SOCKET, socket.SO_SNDTIMEO,
             struct.pack("ll", int(seconds), int((seconds % 1.0) * 1e6)))]


def rto_cap_wanted() -> bool:
    """Whether to ask for TCP_RTO_MAX_MS: yes, unless BITE_TCP_RTO_CAP=off, which makes a
    Linux 6.15+ host behave as every ROS 1 robot's older kernel does (bench/netns_lossy.py
    --rto-cap off measures that)."""
    return os.environ.get("BITE_TCP_RTO_CAP", "on").strip().lower() != "off"


def team_link(rto_cap: Optional[bool] = None) -> List[Option]:
    def tcp(name: int, value: int) -> Option:
        return (socket.IPPROTO_TCP, name, struct.pack("i", value))
    cap = [tcp(TCP_RTO_MAX_MS, RTO_MAX_MS)] if (rto_cap_wanted() if rto_cap is None
                                                else rto_cap) else []
    return [tcp(TCP_THIN_LINEAR_TIMEOUTS, 1), *cap,
            tcp(socket.TCP_USER_TIMEOUT, USER_TIMEOUT_MS), tcp(socket.TCP_SYNCNT, SYN_COUNT)]


def set_options(sock: socket.socket, options: List[Option], refused: Set[int]) -> None:
    """Set each of `options` on `sock`, but those in `refused`; one this kernel does not
    know (or not with this value) is added to `refused` and not tried again."""
    for level, name, value in options:
        if name in refused:
            continue
        try:
            sock.setsockopt(level, name, value)
        except OSError as error:
            if error.errno in (errno.ENOPROTOOPT, errno.EINVAL, errno.EOPNOTSUPP):
                refused.add(name)
            # otherwise the socket closed meanwhile: its owner finds out


_REFUSED: Set[int] = set()   # by this kernel, in this process
_TEAM_LINK = team_link()     # built once: every socket of the process gets the same
_PLAIN = socket.socket       # the class before tune_this_process replaced it


class _TunedSocket(socket.socket):
    """socket.socket, with team_link() set on each TCP socket as it is made (also the
    ones accept() makes: socket.accept builds them with this module-level class)."""

    def __init__(self, family: int = -1, type: int = -1, proto: int = -1,
                 fileno: Optional[int] = None) -> None:
        super().__init__(family, type, proto, fileno)
        if self.family in (socket.AF_INET, socket.AF_INET6) and \
                self.type == socket.SOCK_STREAM:
            set_options(self, _TEAM_LINK, _REFUSED)


def tune_this_process() -> None:
    """Every TCP socket this process makes from now on gets team_link() (before
    init_node: the first call to the master is a connection too)."""
    socket.socket = _TunedSocket   # type: ignore[misc]


class ConnectionTuner:
    """Sets `options` on every connection of the publishers it is shown, once each."""

    def __init__(self, options: List[Option]) -> None:
        self.options = options
        self._tuned: "weakref.WeakSet[object]" = weakref.WeakSet()
        self.refused: Set[int] = set()   # options this kernel refused (set on none again)

    def tune(self, publisher: Any) -> None:
        """`publisher`: a rospy.Publisher (its impl's connections are tuned)."""
        for connection in list(getattr(publisher.impl, "connections", ())):
            if connection in self._tuned:
                continue
            sock = getattr(connection, "socket", None)
            if isinstance(sock, _PLAIN):   # made before or after tuning
                set_options(sock, self.options, self.refused)
            if sock is not None:
                self._tuned.add(connection)
