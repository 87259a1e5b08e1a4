"""How a robot describes its running entries to teammates (in HEARTBEAT.stack).

One string per entry, `node@ident@member+member@start`, so that the message stays a plain
string[] that rosbag and rostopic show readably. The knowledge base reads it to learn what
a teammate's behaviours depend on and since when (for catch-up); the engine reads it for
team maintenance (who ran what alone).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple


@dataclass(frozen=True)
class StackItem:
    node: str
    ident: str
    team: Tuple[str, ...]
    started: float

    def format(self) -> str:
        return f"{self.node}@{self.ident}@{'+'.join(self.team)}@{self.started:.6f}"


def parse_stack(items: Sequence[str]) -> Optional[List[StackItem]]:
    """The entries described by `items`, or None when any item is malformed."""
    parsed = []
    for text in items:
        parts = text.split("@")
        if len(parts) != 4 or not parts[0] or not parts[1]:
            return None
        try:
            started = float(parts[3])
        except ValueError:
            return None
        team = tuple(m for m in parts[2].split("+") if m)
        parsed.append(StackItem(parts[0], parts[1], team, started))
    return parsed
