"""How soon a robot that keeps being left out of its team's decisions merges back in.

A robot left out of a decision (its teammates' COMMIT leaves it out: one of them holds it
failed) merges at once at the entry the decision was about, and the team expands that
entry again with it. If the teammate that left it out still cannot hear it (a one-way
silence: a TCP connection stalled behind a retransmission timeout that doubled at each
loss, 25 s at 20 % loss now and then), the next decision leaves it out again, and the
team merged, re-allocated and restarted its behaviours four times a second for as long as
the silence lasted: in the simulation a 30 s one-way cut made 400-500 merges, and on ROS,
where every merge stops and starts behaviour processes, the loaded machine stalled more
links in turn and the sample across a lossy link did not end in 240 s.

So the first time it is left out at an entry the robot merges at once, as before; each
further time, while it keeps happening, it waits twice as long (from one retry period up
to two failure timeouts) before merging back, and the rest of the team goes on meanwhile.
A teammate that hears it again readmits it and merges with it itself, so the wait never
delays a healing that the others see first.
"""
from __future__ import annotations

from typing import Dict, Tuple


class MergeBackoff:
    def __init__(self, first: float, longest: float) -> None:
        self.first = first
        self.longest = longest
        self._history: Dict[str, Tuple[float, int]] = {}   # entry -> (last time, times)

    def delay(self, entry: str, now: float) -> float:
        """Seconds to wait before merging back at `entry` after being left out now: none
        the first time, then `first`, twice that, and so on up to `longest`, as long as
        each time follows the last within twice `longest`."""
        last, times = self._history.get(entry, (float("-inf"), 0))
        times = times + 1 if now - last <= 2 * self.longest else 1
        self._history[entry] = (now, times)
        if times == 1:
            return 0.0
        return min(self.first * 2 ** (times - 2), self.longest)
