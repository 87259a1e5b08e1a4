"""When each teammate was last heard, and at which barrier its heartbeats say it is: the
clocks a robot's failure detection reads.

A teammate silent for the failure timeout is failed; one that is heard but stays at
another barrier for DIVERGED failure timeouts has diverged (a one-way link: it hears us,
we do not reach it). A gap in this robot's own running (stopped, swapped out, starved)
moves every clock on by the gap, so that its own pause is never taken for its teammates'
silence. What a failure means for the stack is the engine's part (bite.engine); this part
keeps the times and answers questions about them, and needs no plan.
"""
from __future__ import annotations

from typing import Container, Dict, Iterable, Optional, Tuple

DIVERGED = 2.0   # failure timeouts a heard member may stay away from a barrier


class Liveness:
    def __init__(self, robot: str, team: Iterable[str], failure_timeout: float) -> None:
        self.robot = robot
        self.team = tuple(sorted(set(team)))
        self.timeout = failure_timeout
        self._last_heard: Dict[str, float] = {}
        # the barrier each teammate's heartbeats name: (barrier, first heard, last heard)
        self._places: Dict[str, Tuple[str, float, float]] = {}

    def expect_all(self, now: float, grace: float) -> None:
        """At start: nobody counts as silent before `grace` seconds from `now`."""
        for member in self.team:
            self._last_heard[member] = now + max(0.0, grace - self.timeout)

    def heard(self, member: str, now: float) -> None:
        self._last_heard[member] = now

    def at_barrier(self, member: str, barrier: str, now: float) -> None:
        """`member`'s heartbeat says it is at `barrier` ("" for none)."""
        known = self._places.get(member)
        since = known[1] if known is not None and known[0] == barrier else now
        self._places[member] = (barrier, since, now)

    def barrier_of(self, member: str) -> Optional[str]:
        """The barrier `member`'s last heartbeat named, None before any."""
        known = self._places.get(member)
        return None if known is None else known[0]

    def shift(self, gap: float) -> None:
        """This robot did not run for `gap` seconds: every clock moves on by it."""
        for member in self._last_heard:
            self._last_heard[member] += gap
        self._places = {m: (b, since + gap, heard + gap)
                        for m, (b, since, heard) in self._places.items()}

    def silent(self, member: str, now: float) -> bool:
        """Not heard for more than the failure timeout."""
        return now - self._last_heard.get(member, now) > self.timeout

    def silent_at(self, member: str, now: float) -> float:
        """When `member` will count as silent if nothing more is heard from it."""
        return self._last_heard.get(member, now) + self.timeout

    def hears(self, now: float) -> Tuple[str, ...]:
        """The teammates heard within the failure timeout, this robot first; empty when
        it hears everyone (the usual case, so heartbeats stay short)."""
        limit = now - self.timeout
        heard = [m for m in self.team if m != self.robot and
                 self._last_heard.get(m, now) >= limit]
        if len(heard) == len(self.team) - 1:
            return ()
        return (self.robot, *heard)

    def elsewhere(self, member: str, barrier: str, entered: float, decided: Container[str],
                  now: float) -> Optional[str]:
        """The barrier `member` is at ("" for none) if it has been elsewhere all along
        for DIVERGED failure timeouts while this robot waits for it at `barrier`
        (entered at `entered`): at a barrier that is not this one and not one this
        robot `decided` (behind, it waits for its method or a COMMIT). None otherwise,
        and for a member heard at no barrier yet, or not since this robot entered."""
        if member not in self._places:
            return None
        theirs, since, heard = self._places[member]
        if theirs == barrier or theirs in decided or heard < entered:
            return None
        if now - max(since, entered) <= DIVERGED * self.timeout:
            return None
        return theirs
