"""When to ask again for something that should be there and is not: a doubling wait.

A robot that misses a teammate's connection on the team topic asks the ROS master which
publishers it has (bite.ros.link.team_links). Asking at once would ask during every start
(connections take a moment to be made) and every failure; asking once a second for a
teammate that is gone for good would, at 32 robots, be most of what the master is asked.
So the first question waits `first` seconds of the want, each next one twice as long as
the one before, up to `most`; the want ending starts the count over. Pure: the caller
says what time it is and whether it still wants.
"""
from __future__ import annotations

from typing import Optional


class AskLater:
    """Says when a want that lasts is due a question (`due`)."""

    def __init__(self, first: float, most: float) -> None:
        if not 0 < first <= most:
            raise ValueError(f"AskLater needs 0 < first <= most (got {first}, {most})")
        self.first = first
        self.most = most
        self._wait = first
        self._next: Optional[float] = None    # None: nothing is wanted now

    def due(self, now: float, wanted: bool) -> bool:
        """Whether to ask now: `wanted` has held for the wait since the want began or
        since the last question. A True moves the next question a doubled wait on."""
        if not wanted:
            self._next, self._wait = None, self.first
            return False
        if self._next is None:
            self._next = now + self._wait
            return False
        if now < self._next:
            return False
        self._wait = min(self._wait * 2, self.most)
        self._next = now + self._wait
        return True
