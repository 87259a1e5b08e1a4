"""Which numbered FACT messages of each teammate one knowledge base has: the Receipts.

Every FACT message a knowledge base sends to a teammate carries a sequence number of its
own for that teammate (1, 2, ...). The receiver keeps, per origin, the highest number up
to which it has them all (`contig`, what its ACK says), the numbers above that it has,
the highest it knows exists (from the messages and the origin's DIGEST), since when it
has known of a gap, and when it last asked (NACK) for the missing ones. A gap is asked
for after nack_delay and again every retry_period until it is filled (bite.knowledge.base's on_tick).
"""
from __future__ import annotations

from typing import Dict, Iterator, List, Set, Tuple

NEVER = -1e9


class Receipts:
    """The sequences received from each origin, and the gaps among them."""

    def __init__(self) -> None:
        self._got: Dict[str, Set[int]] = {}        # received above contig
        self._contig: Dict[str, int] = {}
        self._known_last: Dict[str, int] = {}
        self._gap_since: Dict[str, float] = {}
        self._nacked: Dict[str, float] = {}

    def take(self, origin: str, seq: int, now: float) -> bool:
        """Sequence `seq` of `origin` arrived: False for one had already."""
        got = self._got.setdefault(origin, set())
        contig = self._contig.get(origin, 0)
        if seq <= contig or seq in got:
            return False
        got.add(seq)
        while contig + 1 in got:
            contig += 1
            got.discard(contig)
        self._contig[origin] = contig
        if self.missing(origin):
            self._gap_since.setdefault(origin, now)
        else:
            self._gap_since.pop(origin, None)
        return True

    def told_last(self, origin: str, last: int, now: float) -> None:
        """`origin`'s DIGEST: its last sequence for us (a lost tail shows up as a gap)."""
        if last > self._known_last.get(origin, 0):
            self._known_last[origin] = last
        if self.missing(origin):
            self._gap_since.setdefault(origin, now)

    def contig(self, origin: str) -> int:
        return self._contig.get(origin, 0)

    def missing(self, origin: str) -> List[int]:
        """Sequences of `origin` known to exist (seen or digested) but not received."""
        got = self._got.get(origin, set())
        top = max(self._known_last.get(origin, 0), max(got, default=0))
        contig = self._contig.get(origin, 0)
        return [s for s in range(contig + 1, top + 1) if s not in got]

    def due(self, now: float, delay: float, retry: float) -> Iterator[Tuple[str, List[int]]]:
        """Each origin whose gap is due to be asked for now, with what is missing (an
        origin whose gap filled meanwhile is dropped); it counts as asked."""
        for origin, since in list(self._gap_since.items()):
            if now - since >= delay and now - self._nacked.get(origin, NEVER) >= retry:
                missing = self.missing(origin)
                if not missing:
                    del self._gap_since[origin]
                    continue
                self._nacked[origin] = now
                yield origin, missing

    def next_due(self, deadline: float, delay: float, retry: float) -> float:
        for origin, since in self._gap_since.items():
            deadline = min(deadline, max(since + delay,
                                         self._nacked.get(origin, NEVER) + retry))
        return deadline

    def forget(self, origin: str) -> None:
        """`origin` started again and numbers from 1: what came from it is forgotten."""
        for table in (self._got, self._contig, self._known_last, self._gap_since,
                      self._nacked):
            table.pop(origin, None)
