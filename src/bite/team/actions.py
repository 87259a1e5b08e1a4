"""What the cores ask their shells to do, and how a shell carries it out.

The engine (bite.engine) and the knowledge base (bite.knowledge.base) return actions; BITE.py, the
knowledge base node and bite.sim.simulation each carry them out through one table from the type of
an action to its handler. An action a shell has no handler for raises UnhandledAction:
an action added to a core and forgotten in a shell fails the shell's tests instead of
being dropped without a word.
"""
from __future__ import annotations

from typing import Any, Callable, Iterable, Mapping, Union

from bite.knowledge.base import Deliver, ToEngine
from bite.team.messages import (CallAllocate, CallVote, EngineEvent, Halt, Inform, Send,
                           StartEntry, StopEntry)

Action = Union[Send, StartEntry, StopEntry, CallAllocate, CallVote, Inform, EngineEvent,
               Halt, Deliver, ToEngine]
Handlers = Mapping[type, Callable[..., None]]


class UnhandledAction(TypeError):
    """A shell was given an action it has no handler for (a programming error)."""


def carry_out(handlers: Handlers, actions: Iterable[object], shell: str,
              *context: Any) -> None:
    """Each action in order, by its handler: `handler(*context, action)`."""
    for action in actions:
        handler = handlers.get(type(action))
        if handler is None:
            raise UnhandledAction(f"{shell} has no handler for {type(action).__name__}: "
                                  f"{action!r}")
        handler(*context, action)
