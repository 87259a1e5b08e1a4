"""The team channel over UDP: each node sends every team message to each teammate as
datagrams (bite.team.datagrams), and the main node receives on one socket of its own.

Why: over the team topic every message rides one TCP connection per pair, so one lost
segment holds every later message of that pair until it is sent again, and the kernel
waits longer at each loss in a row. BITE's protocol carries its own reliability (READYs
sent again, COMMITs for late members, the knowledge channel's sequences, ACKs, NACKs and
DIGESTs, heartbeats), so a lost datagram costs one message, never the ones behind it.

Where teammates listen: with one ROS master for the team, each main node announces
`host:port` as the parameter `/bite/udp/<robot>` and every node reads the others' there
(again every half second until it has them all, then every five seconds: a restarted
robot listens on a new port). With a master per robot, a roster file names every robot's
address (bite.team.roster) and nobody asks a master; a robot whose master is gone keeps
its team channel either way.
"""
from __future__ import annotations

import itertools
import socket
import threading
import time
from typing import Callable, Dict, Iterable, Optional

import rosgraph.network
import rospy

from bite.team.datagrams import Reassembly, frames
from bite.team.roster import Address, parse_announced

ANNOUNCED = "/bite/udp"
LOOK_UNTIL_ALL = 0.5      # s between looks while a teammate's address is unknown
LOOK_AGAIN = 5.0          # s between looks once every address is known
RECEIVE_BUFFER = 4 << 20  # bytes: a burst of a whole team's heartbeats waits here


class AddressBook:
    """Where each teammate's main node listens: from a roster, or read from the master."""

    def __init__(self, robot: str, team: Iterable[str],
                 roster: Optional[Dict[str, Address]] = None) -> None:
        self.robot = robot
        self.team = tuple(m for m in team if m != robot)
        self._roster = roster
        self._known: Dict[str, Address] = dict(roster or {})
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None

    def announce(self, port: int) -> None:
        """Tell teammates on this robot's master where its main node listens."""
        if self._roster is None:
            rospy.set_param(f"{ANNOUNCED}/{self.robot}",
                            f"{rosgraph.network.get_host_name()}:{port}")

    def start(self) -> None:
        """Read the teammates' addresses from the master from now on (no roster)."""
        if self._roster is None and self._thread is None:
            self._thread = threading.Thread(target=self._look, name="bite-addresses",
                                            daemon=True)
            self._thread.start()

    def of(self, member: str) -> Optional[Address]:
        with self._lock:
            return self._known.get(member)

    def known(self) -> int:
        with self._lock:
            return sum(1 for m in self.team if m in self._known)

    def close(self) -> None:
        self._stop.set()

    def _look(self) -> None:
        while not self._stop.is_set():
            try:
                announced = rospy.get_param(ANNOUNCED, {})
            except Exception:  # noqa: BLE001 - the master away: keep what is known
                announced = {}
            fresh = parse_announced(announced, self.robot)
            with self._lock:
                self._known.update(fresh)
            wait = LOOK_AGAIN if self.known() == len(self.team) else LOOK_UNTIL_ALL
            self._stop.wait(wait)


class DatagramLink:
    """One node's UDP socket for the team channel. With `on_payload` it also receives:
    each whole message's payload goes to it, and each frame it cannot take to
    `on_refused(cause)` (counted there; nothing here raises into the node)."""

    def __init__(self, addresses: AddressBook, port: int = 0,
                 on_payload: Optional[Callable[[bytes], None]] = None,
                 on_refused: Optional[Callable[[str], None]] = None) -> None:
        self.addresses = addresses
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECEIVE_BUFFER)
        self._sock.bind(("0.0.0.0", port if on_payload is not None else 0))
        self.port = self._sock.getsockname()[1]
        self._numbers = itertools.count(1)
        self._send_lock = threading.Lock()
        self._on_payload, self._on_refused = on_payload, on_refused
        self._reassembly = Reassembly()
        self._closed = False
        if on_payload is not None:
            threading.Thread(target=self._receive, name="bite-datagrams",
                             daemon=True).start()

    def send(self, payload: bytes, to: Iterable[str]) -> int:
        """`payload` to each of `to` whose address is known: how many it went to.
        Raises TooLarge for a payload no number of frames carries."""
        with self._send_lock:
            parts = frames(next(self._numbers), payload)
            sent = 0
            for member in to:
                address = self.addresses.of(member)
                if address is None:
                    continue
                try:
                    for part in parts:
                        self._sock.sendto(part, address)
                    sent += 1
                except OSError:
                    pass        # an unreachable host is a lost datagram, as on the air
            return sent

    def close(self) -> None:
        self._closed = True
        self.addresses.close()
        self._sock.close()

    def _receive(self) -> None:
        assert self._on_payload is not None
        while not self._closed:
            try:
                frame, source = self._sock.recvfrom(65535)
            except OSError:
                return          # closed
            payload, refusal = self._reassembly.take(source, frame, time.monotonic())
            if refusal is not None and self._on_refused is not None:
                self._on_refused(refusal)
            if payload is not None:
                self._on_payload(payload)
