"""When a robot's knowledge base hears of the robot's running entries.

The knowledge base routes facts by the entries that run (its own and its teammates'), and
gives each entry's behaviour its team without the members held failed. It needs the new
entries before their behaviours attach, and a stopped behaviour ignores what it is still
sent, so it hears of them once the robot settled (no barrier open) or halted, and only
when they changed: not at every step of a transition (the pop, each expansion), which
would wake it once more per step while the team decides. Both shells use this: the ROS
main node publishes its status on `knowledge/stack` when `news` says so, the simulation
hands the entries to its knowledge base.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

from bite.engine import HALTED, Engine
from bite.engine.view import StatusView
from bite.team.stackinfo import StackItem


def status_view(engine: Engine) -> StatusView:
    return engine.view()


@dataclass(frozen=True)
class StackNews:
    items: Tuple[StackItem, ...]     # the running entries, bottom first
    failed: Tuple[str, ...]          # the teammates the engine holds failed


class StackFeed:
    def __init__(self) -> None:
        self._last: Optional[tuple] = None

    def news(self, view: StatusView) -> Optional[StackNews]:
        """What the knowledge base should hear now, or None (unsettled, or unchanged)."""
        halted = view.phase == HALTED
        if view.barrier and not halted:
            return None
        running = [e for e in view.stack if e.ident in view.running]
        key = (halted, tuple((e.ident, e.team) for e in view.stack),
               tuple(e.ident for e in running), view.failed)
        if key == self._last:
            return None
        self._last = key
        return StackNews(tuple(StackItem(e.node, e.ident, e.team, 0.0) for e in running),
                         view.failed)
