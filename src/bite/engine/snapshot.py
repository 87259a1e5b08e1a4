"""A state as plain data: printed, compared, and digested.

`snapshot` walks a state (a robot's bite.engine.state.RobotState, or a knowledge base)
and writes every field that can change as plain data: numbers, strings, tuples, and
records named by their class. What cannot change in a run (the plan, the configuration)
and what only counts (the message counters) are left out, and so are a part's caches of
what its other fields determine (the names in its class's DERIVED: filled or not, they
say nothing). Two engines with equal snapshots behave alike from then on, for any input:
that is what `bite_explore` needs to deduplicate states, and what a test compares.

Canonical: a set is written sorted (its iteration order follows PYTHONHASHSEED, and the
engine never depends on it); a dict keeps its insertion order (the engine reads some in
that order, e.g. teammates' stacks in the order they were first heard), so two states
that differ only there count as two, which is sound. An object met twice (parts share
Peers and the Outbox) is written once and referred to by number afterwards.
"""
from __future__ import annotations

import enum
import hashlib
from typing import Any, Dict, Tuple

from bite.engine.config import EngineConfig
from bite.plan.model import Plan
from bite.team.messages import Counters

# fixed for a run, or statistics: not part of the state
LEFT_OUT = (Plan, EngineConfig, Counters)


def snapshot(state: object) -> tuple:
    """`state` as nested tuples of plain values."""
    return _value(state, {})


def digest(state: object) -> str:
    """A short, stable name of `state`: equal snapshots, equal digests."""
    return hashlib.sha256(repr(snapshot(state)).encode("utf-8")).hexdigest()[:16]


def pretty(value: Any, indent: str = "") -> str:
    """A snapshot for a reader: one field a line, records indented under their class."""
    if isinstance(value, tuple) and len(value) > 1 and isinstance(value[0], str) and all(
            isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], str)
            for item in value[1:]):
        inner = indent + "  "
        lines = [value[0]] + [f"{inner}{name}: {pretty(item, inner)}"
                              for name, item in value[1:]]
        return "\n".join(lines)
    return repr(value)


def _value(value: Any, seen: Dict[int, int]) -> Any:
    if value is None or isinstance(value, (bool, int, float, str, bytes)):
        return value
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, (list, tuple)):
        return tuple(_value(item, seen) for item in value)
    if isinstance(value, (set, frozenset)):
        return ("set",) + tuple(sorted((_value(item, seen) for item in value), key=repr))
    if isinstance(value, dict):
        return ("dict",) + tuple((_value(k, seen), _value(v, seen)) for k, v in value.items())
    if callable(value) and not hasattr(value, "__dict__"):
        return ("fn", getattr(value, "__qualname__", type(value).__name__))
    known = seen.get(id(value))
    if known is not None:
        return ("ref", known)
    seen[id(value)] = len(seen)
    return (type(value).__name__,) + _fields(value, seen)


def _fields(value: Any, seen: Dict[int, int]) -> Tuple[Tuple[str, Any], ...]:
    fields = getattr(value, "__dict__", None)
    if fields is None:
        raise TypeError(f"bite.engine.snapshot: cannot write a {type(value).__name__}")
    derived = getattr(type(value), "DERIVED", ())
    return tuple((name, _value(item, seen)) for name, item in fields.items()
                 if name not in derived and not isinstance(item, LEFT_OUT))
