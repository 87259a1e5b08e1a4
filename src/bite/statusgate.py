"""When a robot's change of state goes out on its latched bite/status topic.

Each READY a barrier collects changes whom the robot still waits for. Sending a status
for each (eight robots: 56 per decision, each built, serialized and written while the
team decides) costs CPU at the busiest moment of a transition, for lists nobody can read
in the few milliseconds a barrier takes. So a change of the waiting list alone is held
back `hold` seconds: a barrier that completes sooner never shows its intermediate lists;
one that hangs (a teammate lost or slow) shows whom it waits for within `hold` of each
change. Every other change (phase, stack, running entries, barrier, failures) goes out
at once, and takes any held list with it.
"""
from __future__ import annotations

from typing import Optional, Tuple


class StatusGate:
    """Says, for each state offered, whether to publish it now."""

    def __init__(self, hold: float) -> None:
        self.hold = hold
        self.due: Optional[float] = None     # when the held waiting list must go out
        self._sent: Optional[Tuple[tuple, tuple]] = None

    def offer(self, state: tuple, waiting: tuple, barrier: str, now: float) -> bool:
        """True: publish (`state`, `waiting`) now. `state` is everything but the waiting
        list, `barrier` the open barrier's identity ("" for none). Offer the current
        state again once `due` has passed: the held list goes out then."""
        if self._sent == (state, waiting):
            self.due = None
            return False
        held = bool(barrier) and self._sent is not None and self._sent[0] == state
        if held and (self.due is None or now < self.due):
            if self.due is None:
                self.due = now + self.hold
            return False
        self.due = None
        self._sent = (state, waiting)
        return True
