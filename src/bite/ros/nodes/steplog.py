"""BITE.py's log lines of a transition, written as one line per level.

Every event BITE.py publishes on bite/events is also a log line for people (START, STOP,
HALT; FAILURE as a warning). A rospy log line is dear: the console, the node's log file,
and /rosout, whose handler publishes through a thread of its own, and the rosout node
that writes it again. At 8 robots the two lines of each robot's transition (STOP of the
old entry when it ends, START of the next once the team voted) were a fifth of the
team's CPU per decision (bench/PROFILE.md). So the lines of one engine step (a message,
an answer or a tick taken by the engine) are written together, and while the robot waits
at a barrier its lines wait for the decision's (at most a second, BITE.py's LOG_HOLD; a
warning is not held):

    [robot1] STOP move_to_destination team=[robot1,robot2] (...); START patrol team=[robot1,robot2]

Lines of levels nobody listens to (DECISION's debug, unless the node's logger is set to
debug) are not written at all.
"""
from __future__ import annotations

import contextlib
import itertools
import logging
from typing import Callable, Iterator, List, Tuple

Write = Callable[[int, str], None]   # (logging level, whole line)


class StepLog:
    """Lines held until their step ends, or their transition's decision; a line logged
    outside a step is written at once, after those held. Not thread-safe: BITE.py calls
    it from its engine's thread only."""

    def __init__(self, prefix: str, write: Write,
                 enabled: Callable[[int], bool] = logging.getLogger("rosout").isEnabledFor
                 ) -> None:
        self._prefix = prefix
        self._write = write
        self._enabled = enabled
        self._depth = 0
        self._held: List[Tuple[int, str, float]] = []    # (level, body, when logged)

    @contextlib.contextmanager
    def step(self, deciding: Callable[[], bool] = lambda: False) -> Iterator[None]:
        """Hold the lines logged inside. Steps may nest; at the end of the outermost,
        the lines are written unless `deciding()` (the robot waits at a barrier) and
        none of them is a warning."""
        self._depth += 1
        try:
            yield
        finally:
            self._depth -= 1
            if self._depth == 0 and (not deciding() or any(
                    level >= logging.WARNING for level, _b, _t in self._held)):
                self._write_held()

    def line(self, level: int, body: str, now: float) -> None:
        """`body` without the robot's prefix, e.g. "START patrol team=[robot1]"."""
        if self._enabled(level):
            self._held.append((level, body, now))
        if self._depth == 0:
            self._write_held()

    def flush_before(self, when: float) -> None:
        """Write the held lines if the oldest was logged before `when`: a robot that
        waits long at a barrier still shows what it did."""
        if self._held and self._held[0][2] < when:
            self._write_held()

    def _write_held(self) -> None:
        held, self._held = self._held, []
        for level, run in itertools.groupby(held, key=lambda line: line[0]):
            self._write(level, f"{self._prefix} " + "; ".join(body for _l, body, _t in run))
