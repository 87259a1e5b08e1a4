"""The steps of a World the explorer chooses among, as values: a step is a verb and its
argument (`("deliver", "2")`: the third message in flight arrives; `("answer", "0/3")`:
the first call gets the fourth answer its contract allows), taken by `take` and
said by `describe` the way a person reads a trace."""
from __future__ import annotations

from typing import Tuple

from bite.explore.answers import allowed
from bite.explore.world import World

Step = Tuple[str, str]

VERBS = ("answer", "deliver", "finish", "tell", "tick", "lose", "duplicate", "kill",
         "restart")


def take(world: World, step: Step) -> None:
    verb, arg = step
    if verb == "deliver":
        world.deliver(int(arg))
    elif verb == "lose":
        world.lose(int(arg))
    elif verb == "answer":
        index, _slash, choice = arg.partition("/")
        world.answer(int(index), int(choice or 0))
    elif verb == "tick":
        world.tick(arg)
    elif verb == "finish":
        world.finish(arg)
    elif verb == "tell":
        world.tell(arg)
    elif verb == "duplicate":
        world.duplicate(int(arg))
    elif verb == "kill":
        world.kill(arg)
    elif verb == "restart":
        world.restart(arg)
    else:
        raise ValueError(f"unknown step {step}")


def describe(world: World, step: Step) -> str:
    """`step` as a person reads it, in the state before it is taken."""
    verb, arg = step
    if verb in ("deliver", "lose", "duplicate"):
        flight = world.flights[int(arg)]
        what = f"{flight.msg.kind} {flight.msg.barrier}".rstrip()
        return f"{verb} {flight.sender}->{flight.receiver} {what}"
    if verb == "answer":
        index, slash, choice = arg.partition("/")
        robot, call = world.calls[int(index)]
        said = (f"answer {robot} {type(call).__name__} {getattr(call, 'method', '')}"
                f" #{getattr(call, 'request', '')}")    # two calls of one robot differ
        options = allowed(call, robot) if slash else []
        if options:
            got = options[int(choice)]
            team = getattr(got, "team", None)
            said += f" -> {got.node}" + (f" [{','.join(team)}]" if team else "")
        elif slash:
            said += " -> (no answer allowed)"
        return said
    if verb == "finish":
        entry = world.finishing(arg)
        keys = world.plan.nodes[entry.node].termconds if entry else ()
        return f"finish {arg} {entry.node if entry else '?'} writes {' '.join(keys)}"
    if verb == "tell":
        entry = world.telling(arg)
        keys = world.plan.dependency_keys(entry.node) if entry else ()
        return f"tell {arg} {entry.node if entry else '?'} writes {' '.join(keys)}"
    return f"{verb} {arg}"
