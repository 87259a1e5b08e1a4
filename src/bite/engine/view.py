"""What a robot's status says, as one snapshot the engine returns (Engine.view).

Shells publish it (ROS: bite/status), the monitor and the knowledge base's feed read it
(bite.knowledge.stackfeed); none of them reads the engine's fields.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Tuple

from bite.team.messages import Entry


@dataclass(frozen=True)
class StatusView:
    """What a robot's status says (ROS: bite/status): its phase, its stack and which of
    its entries run, the barrier it is at and whom it waits for there, the teammates it
    holds failed. Two equal views publish the same status, so a shell publishes one only
    when the view changed; the knowledge base's news is a part of it."""

    phase: str
    stack: Tuple[Entry, ...]
    running: Tuple[str, ...]         # idents of the running entries, sorted
    barrier: str
    waiting_for: Tuple[str, ...]
    failed: Tuple[str, ...]          # sorted
