"""The simulated network between the robots: the Links.

Every team message is broadcast; each copy to each robot is delayed (a mean one-way
delay with jitter), and by NetConfig dropped or duplicated, unless the link is cut (one
direction: the receiver hears nothing from the sender for a while) or lossy: a TCP
connection that loses packets and sends them again, so that nothing is lost but what
follows a lost packet waits behind it. The random draws come from the simulation's one
generator, in the order the copies are sent, so a seed replays the same run.
"""
from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Dict, List, Tuple

RTO_MIN = 0.2           # Linux's least TCP retransmission timeout
LINUX_RTO_MAX = 120.0   # and the most it grows to, unless a socket asks for less


@dataclass(frozen=True)
class NetConfig:
    """The network: mean one-way delay, its jitter, and per-copy loss/duplication."""

    delay: float = 0.002
    jitter: float = 0.002
    drop: float = 0.0
    duplicate: float = 0.0
    # A lossy link's TCP as bite.ros.link.sockets sets up the team topic's connections: the
    # first `linear_retries` retransmissions of a flight wait RTO_MIN each (linear
    # timeouts for a thin stream), later ones double the wait, up to `rto_max` (1 s:
    # Linux 6.15 and later; an older kernel keeps LINUX_RTO_MAX). Linux's defaults, as
    # rospy leaves them: linear_retries=0, rto_max=LINUX_RTO_MAX.
    linear_retries: int = 6
    rto_max: float = 1.0


class Links:
    """When each copy of a message reaches each robot, if it does."""

    def __init__(self, net: NetConfig, rng: random.Random) -> None:
        self.net = net
        self.rng = rng
        self._cuts: List[Tuple[str, str, float, float]] = []
        self._lossy: List[Tuple[str, str, float, float, float]] = []
        self._dropping: List[Tuple[str, str, float, float, float]] = []
        self._stalls: List[Tuple[str, str, float, float]] = []
        self._stream_last: Dict[Tuple[str, str], float] = {}   # by (sender, receiver)
        # the latest flight of each lossy link: (when it leaves, when it arrives)
        self._flights: Dict[Tuple[str, str], Tuple[float, float]] = {}

    def cut(self, sender: str, receiver: str, start: float, end: float) -> None:
        """`receiver` hears nothing from `sender` between virtual times `start` and `end`
        (one direction of one link: an overloaded robot, a flaky radio), while both go
        on hearing everyone else."""
        self._cuts.append((sender, receiver, start, end))

    def lossy(self, sender: str, receiver: str, loss: float, start: float,
              end: float) -> None:
        """The link from `sender` to `receiver` loses each packet with probability `loss`
        between virtual times `start` and `end`, and is a TCP connection, as rospy's
        are: nothing is lost, but a lost packet is sent again after a retransmission
        timeout that doubles at each further loss, and what was sent after it waits
        behind it (head-of-line blocking); NetConfig says how the timeout grows. With
        Linux's defaults, at 20 % loss a stall of seconds is common,
        while every message still arrives, in order: unlike `cut`, or the network's
        drop, which loses single messages."""
        self._lossy.append((sender, receiver, loss, start, end))

    def dropping(self, sender: str, receiver: str, loss: float, start: float,
                 end: float) -> None:
        """The link from `sender` to `receiver` carries datagrams (the udp team channel,
        bite.ros.link.udp) and loses each with probability `loss` between virtual times
        `start` and `end`: a lost one is gone, and nothing waits behind it."""
        self._dropping.append((sender, receiver, loss, start, end))

    def stall(self, sender: str, receiver: str, start: float, end: float) -> None:
        """What `sender` sends `receiver` between virtual times `start` and `end` waits
        and arrives at `end`, in order, with nothing lost: a TCP connection stalled
        behind one segment sent again and again, or a radio link that holds its queue
        while it is down (head-of-line blocking, for seconds)."""
        self._stalls.append((sender, receiver, start, end))

    def delays(self, sender: str, receiver: str, now: float) -> List[float]:
        """From `now`, when each copy of a message `sender` sends now reaches
        `receiver` (none: cut, or dropped)."""
        if any(s == sender and r == receiver and start <= now < end
               for s, r, start, end in self._cuts):
            return []
        held = max((end for s, r, start, end in self._stalls
                    if s == sender and r == receiver and start <= now < end), default=0.0)
        if held:
            return [held - now + self._stream_delay(sender, receiver, 0.0, held)]
        loss = max((lost for s, r, lost, start, end in self._lossy
                    if s == sender and r == receiver and start <= now < end), default=0.0)
        if loss or (sender, receiver) in self._stream_last:
            # (once lossy, in order for good: nothing overtakes what is held)
            return [self._stream_delay(sender, receiver, loss, now)]
        if self._dropping:
            lost = max((p for s, r, p, start, end in self._dropping
                        if s == sender and r == receiver and start <= now < end), default=0.0)
            if lost and self.rng.random() < lost:
                return []
        copies = 0 if self.rng.random() < self.net.drop else 1
        if copies and self.rng.random() < self.net.duplicate:
            copies = 2
        return [max(0.0, self.rng.gauss(self.net.delay, self.net.jitter))
                for _ in range(copies)]

    def _stream_delay(self, sender: str, receiver: str, loss: float, now: float) -> float:
        """When a message sent now over a lossy TCP link arrives, from now.

        A connection sends in flights: a message written while the link is clear goes
        out at once; one written while an earlier flight is still on its way (stalled
        behind a retransmission) waits in the send buffer and goes out with everything
        written meanwhile in the next flight, once that one has arrived (after a
        retransmission timeout TCP sends one segment, then opens its window again as
        acknowledgements come). Each flight takes the network's delay, plus a
        retransmission timeout for each time it is lost in a row (Linux's least, 0.2 s,
        the same for the first NetConfig.linear_retries of them, then doubled at each
        loss up to NetConfig.rto_max); nothing overtakes what was written before it. (A draw
        per message instead, each with its own retransmissions from 0.2 s, made the
        stalls of a busy connection longer, the more it sent: messages written during
        a stall are not segments of their own on the wire.)"""
        link = (sender, receiver)
        last = self._stream_last.get(link, 0.0)
        start, arrives = self._flights.get(link, (0.0, 0.0))
        if now < start:
            when = arrives             # the flight that waits for the stall to end
        else:
            sent = now if now >= last else last
            stall, timeout, tries = 0.0, RTO_MIN, 0
            while self.rng.random() < loss:
                stall += timeout
                tries += 1
                if tries > self.net.linear_retries:
                    timeout = min(2 * timeout, self.net.rto_max)
            when = sent + max(0.0, self.rng.gauss(self.net.delay, self.net.jitter)) + stall
            self._flights[link] = (sent, when)
        when = max(when, last + 1e-6)
        self._stream_last[link] = when
        if self._flights[link][1] < when:
            self._flights[link] = (self._flights[link][0], when)
        return when - now
