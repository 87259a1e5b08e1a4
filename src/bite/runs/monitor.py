"""The team at a glance: what `bite_monitor` shows, live or replayed from a bag.

A pure view model: it is fed statuses, events, heartbeats and facts (from ROS topics or
from a recorded bag) and renders one row per robot (phase, stack with sub-teams and
params, the barrier it waits at and for whom, the age of its last heartbeat, failures),
then the last decisions and knowledge updates.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Deque, Dict, List, Sequence, Tuple

from bite.team import causes
from bite.team.eventkinds import MASTER_NEWS, TEAM_NEWS
from bite.team.eventkinds import DECISION


@dataclass
class RobotRow:
    phase: str = "?"
    stack: Tuple[str, ...] = ()
    barrier: str = ""
    waiting: Tuple[str, ...] = ()
    failed: Tuple[str, ...] = ()
    heard: float = 0.0


@dataclass
class TeamView:
    rows: Dict[str, RobotRow] = field(default_factory=dict)
    decisions: Deque[str] = field(default_factory=lambda: deque(maxlen=8))
    facts: Deque[str] = field(default_factory=lambda: deque(maxlen=6))
    failures: Deque[str] = field(default_factory=lambda: deque(maxlen=4))
    start: float = 0.0

    def row(self, robot: str) -> RobotRow:
        return self.rows.setdefault(robot, RobotRow())

    def status(self, robot: str, phase: str, stack: Sequence[str], barrier: str,
               waiting: Sequence[str], failed: Sequence[str]) -> None:
        row = self.row(robot)
        row.phase, row.stack, row.barrier = phase, tuple(stack), barrier
        row.waiting, row.failed = tuple(waiting), tuple(failed)

    def heartbeat(self, robot: str, stamp: float) -> None:
        self.row(robot).heard = stamp

    def event(self, stamp: float, robot: str, kind: str, node: str, team: Sequence[str],
              params: str, detail: str, cause: str = "") -> None:
        at = stamp - self.start
        if kind == DECISION:
            what = f"{node}[{','.join(team)}]" + (f"({params})" if params else "")
            if cause in causes.NO_NEW_ENTRY:
                what = detail.split(": ", 1)[-1]
            self.decisions.append(f"{at:8.2f}s {robot:>8} {what}")
        elif kind in TEAM_NEWS + MASTER_NEWS:
            self.failures.append(f"{at:8.2f}s {robot:>8} {kind.lower()} {node} {detail}")

    def fact(self, stamp: float, key: str, value: str, origin: str) -> None:
        self.facts.append(f"{stamp - self.start:8.2f}s {origin:>8} {key} := {value}")

    def render(self, now: float, width: int = 120) -> List[str]:
        lines = [f"BITE team monitor  t={now - self.start:7.2f}s  robots={len(self.rows)}",
                 f"{'robot':<9}{'phase':<11}{'hb age':>7}  stack (node[team](params))"
                 "  | waiting at barrier for", "-" * min(width, 120)]
        for robot in sorted(self.rows):
            row = self.rows[robot]
            age = f"{now - row.heard:5.1f}s" if row.heard else "    ?"
            stack = " > ".join(row.stack) or "-"
            wait = f" | {row.barrier} for {','.join(row.waiting)}" if row.waiting else ""
            failed = f" | failed: {','.join(row.failed)}" if row.failed else ""
            lines.append(f"{robot:<9}{row.phase:<11}{age:>7}  {stack}{wait}{failed}"[:width])
        lines += ["", "last decisions:"] + [f"  {d}"[:width] for d in self.decisions]
        lines += ["", "last knowledge updates:"] + [f"  {f}"[:width] for f in self.facts]
        if self.failures:
            lines += ["", "failures:"] + [f"  {f}"[:width] for f in self.failures]
        return lines
