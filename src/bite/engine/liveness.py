"""When each teammate was last heard, and at which barrier its heartbeats say it is: the
clocks a robot's failure detection reads.

A teammate silent for the failure timeout is failed; one that is heard but stays at
another barrier for DIVERGED failure timeouts has diverged (a one-way link: it hears us,
we do not reach it). A gap in this robot's own running (stopped, swapped out, starved)
moves every clock on by the gap, so that its own pause is never taken for its teammates'
silence. A teammate's failure timeout follows its link: twice the longest silence longer
than the set timeout that it broke by being heard again (one the set timeout took for a
death) in the last MEMORY set timeouts, never less than the set one, nor
more than GROWTH_MOST times it. On a lossy link TCP's retransmissions stall a
connection for seconds, and a detector with a fixed timeout takes each long stall for a
death: each declaration re-allocates, and each heal merges and re-expands, so the team
makes no progress. Once a link has shown its stalls, they no longer look like deaths; a
link that is good again gets the quick detection back as its stalls are forgotten. What a
failure means for the stack is the engine's part (bite.engine); this part
keeps the times and answers questions about them, and needs no plan.

A teammate this robot does not hear may still be heard by the others: each TCP
connection stalls on its own, so on a bad link one of the team's connections across it
is often stalled while its sender's other connections deliver. A teammate's heartbeat
says whom it hears (`heard`, within their timeouts); a member named there is vouched
for, for two heartbeat periods (the voucher says so at each of them), and is declared
failed only once this robot has not heard it for its timeout and nobody vouches for it
any more, or once this robot itself has not heard it for VOUCH_MOST set timeouts (a
one-way cut that never ends must not stop this robot for good). Only what a robot hears
itself goes into its own heartbeat, so vouches never pass from robot to robot and cannot
keep a dead robot alive: it is declared about two heartbeat periods after its last
listener's timeout ran out.
"""
from __future__ import annotations

from typing import Container, Dict, Iterable, List, Optional, Tuple

DIVERGED = 2.0   # failure timeouts a heard member may stay away from a barrier
GROWTH_MOST = 8.0  # a member's failure timeout grows to at most this many times the set one
MEMORY = 30.0      # set failure timeouts for which a broken silence counts
STALLS_KEPT = 15   # a member's broken silences kept besides the newest (memory per member)
VOUCH_MOST = 60.0  # set failure timeouts a member vouched for may go unheard by this robot


class Liveness:
    def __init__(self, robot: str, team: Iterable[str], failure_timeout: float,
                 heartbeat_period: float = 0.2) -> None:
        self.robot = robot
        self.team = tuple(sorted(set(team)))
        self.timeout = failure_timeout
        # a vouch holds for two heartbeat periods: the voucher says it so often
        self.vouch_holds = 2 * heartbeat_period
        # silences longer than the set timeout that ended, by member: (ended, how long)
        self._stalls: Dict[str, List[Tuple[float, float]]] = {}
        self._last_heard: Dict[str, float] = {}
        self._vouched: Dict[str, float] = {}   # by member: when a teammate last said it hears it
        # the barrier each teammate's heartbeats name: (barrier, first heard, last heard)
        self._places: Dict[str, Tuple[str, float, float]] = {}

    def expect_all(self, now: float, grace: float) -> None:
        """At start: nobody counts as silent before `grace` seconds from `now`."""
        for member in self.team:
            self._last_heard[member] = now + max(0.0, grace - self.timeout)

    def heard(self, member: str, now: float) -> None:
        gap = now - self._last_heard.get(member, now)
        if gap > self.timeout:
            self._stalls[member] = self._recent(member, now)[-STALLS_KEPT:] + [(now, gap)]
        self._last_heard[member] = now

    def vouched(self, by: str, heard: Tuple[str, ...], now: float) -> None:
        """`by`, heard now, says it hears `heard` (empty: everyone)."""
        for member in heard or self.team:
            if member != self.robot and member != by:
                self._vouched[member] = now

    def restarted(self, member: str) -> None:
        """`member` started again: its last silence was a death, not its link's."""
        self._stalls.pop(member, None)

    def timeout_of(self, member: str, now: float) -> float:
        """`member`'s failure timeout now (see the module's docstring). Asked for every
        teammate each time the shell asks the engine for its next deadline, so a member
        without a broken silence (the usual case) is answered without a search."""
        if not self._stalls.get(member):
            return self.timeout
        longest = max((long for _end, long in self._recent(member, now)), default=0.0)
        return min(GROWTH_MOST * self.timeout, max(self.timeout, 2 * longest))

    def _recent(self, member: str, now: float) -> List[Tuple[float, float]]:
        """`member`'s broken silences that ended within the last MEMORY set timeouts."""
        return [(end, long) for end, long in self._stalls.get(member, ())
                if now - end < MEMORY * self.timeout]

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
        for member in self._vouched:
            self._vouched[member] += gap
        self._places = {m: (b, since + gap, heard + gap)
                        for m, (b, since, heard) in self._places.items()}
        self._stalls = {m: [(end + gap, long) for end, long in stalls]
                        for m, stalls in self._stalls.items()}

    def silent(self, member: str, now: float) -> bool:
        """Not heard for more than its failure timeout."""
        return now - self._last_heard.get(member, now) > self.timeout_of(member, now)

    def silent_at(self, member: str, now: float) -> float:
        """When `member` will count as silent if nothing more is heard from it."""
        return self._last_heard.get(member, now) + self.timeout_of(member, now)

    def lost(self, member: str, now: float) -> bool:
        """Silent to this robot, and nobody vouched for it within its timeout (or this
        robot has not heard it for VOUCH_MOST set timeouts): to be declared failed."""
        return now > self.lost_at(member, now)

    def lost_at(self, member: str, now: float) -> float:
        """When `member` will count as lost if nothing more is heard of it."""
        heard = self._last_heard.get(member, now)
        own = heard + self.timeout_of(member, now)
        vouched = self._vouched.get(member)
        if vouched is None:
            return own
        return max(own, min(vouched + self.vouch_holds, heard + VOUCH_MOST * self.timeout))

    def hears(self, now: float) -> Tuple[str, ...]:
        """The teammates heard within their failure timeouts, this robot first; empty
        when it hears everyone (the usual case, so heartbeats stay short)."""
        heard = [m for m in self.team if m != self.robot and not self.silent(m, now)]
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
        if now - max(since, entered) <= DIVERGED * self.timeout_of(member, now):
            return None
        return theirs
