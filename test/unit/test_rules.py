"""The rule tables (test/unit/rules/*.txt, their README says the language): each case a
script of steps on a few real engines and what must follow, so a change of one rule
fails the cases that name it, where a recorded story would only say that something
changed."""
import glob
import math
import os
from typing import List, Optional, Tuple

import pytest

from bite.explore.steps import take
from bite.protocols import Assignment, Choice
from bite.team import causes
from bite.team.messages import CallAllocate
from bite.explore.world import World
from helpers import sample_plan

RULES = os.path.join(os.path.dirname(__file__), "rules")


def cases() -> List[Tuple[str, List[Tuple[int, List[str]]]]]:
    found = []
    for path in sorted(glob.glob(os.path.join(RULES, "*.txt"))):
        current = None
        with open(path, encoding="utf-8") as handle:
            for number, line in enumerate(handle, 1):
                words = line.split("#", 1)[0].split()
                if not words:
                    continue
                if words[0] == "case":
                    current = []
                    found.append(pytest.param(path, number, current, id=(
                        f"{os.path.basename(path)[:-4]}:{'_'.join(words[1:])}")))
                elif current is None:
                    raise ValueError(f"{path}:{number}: a step before the first case")
                else:
                    current.append((number, words))
    return found


def step(world: World, words: List[str]) -> World:
    verb, args = words[0], words[1:]
    if verb == "robots":
        return World(sample_plan(), args)
    if verb == "robots-knowing":
        return World(sample_plan(), args, knowledge=True)
    if verb == "start":
        world.start()
    elif verb == "run":
        world.run(float(args[0]))
    elif verb == "write":
        world.write(args[0], args[1], args[2] if len(args) > 2 else "True")
    elif verb == "end":
        world.end(args[0], args[1], int(args[2]) if len(args) > 2 else 1)
    elif verb == "kill":
        world.kill(args[0])
    elif verb == "restart":
        world.restart(args[0])
    elif verb == "step":
        take(world, (args[0], args[1]))
    elif verb == "cut":
        world.cuts.add((args[0], args[1]))
    elif verb == "isolate":
        world.cuts |= {(a, b) for other in world.team if other != args[0]
                       for a, b in ((args[0], other), (other, args[0]))}
    elif verb == "heal":
        world.cuts.clear()
    elif verb == "lose":
        index = next(i for i, f in enumerate(world.flights) if f.sender == args[0] and
                     f.receiver == args[1] and f.msg.kind == args[2])
        world.lose(index)
    elif verb == "run-until":
        run_until(world, args[0], args[2])
    elif verb == "hold":
        hold(world, args[0], float(args[1]))
    elif verb == "answer":
        answer(world, args[0], args[1], tuple(args[2].split(",")) if len(args) > 2 else None)
    elif verb == "abandon":
        world.take(args[0], "on_abandon", "ROS master lost", causes.MASTER_LOST)
    elif verb == "expect":
        expect(world, args[0], args[1], args[2:])
    else:
        raise ValueError(f"unknown step '{verb}'")
    return world


CALLS = {"allocate": "CallAllocate", "vote": "CallVote"}


def run_until(world: World, robot: str, kind: str) -> None:
    """The continuation until `robot` calls its `kind` method (not answered yet)."""
    for _ in range(10_000):
        if any(r == robot and type(c).__name__ == CALLS[kind] for r, c in world.calls):
            return
        assert world.advance(math.inf), f"{robot} never called its {kind} method"
    raise AssertionError(f"{robot} did not call its {kind} method within 10,000 steps")


def answer(world: World, robot: str, node: str, team: Optional[Tuple[str, ...]]) -> None:
    """`robot`'s method call answered with `node` (and, for an allocation, `team`: the
    call's own team when not given), whatever its method would say."""
    index = next((i for i, (r, _c) in enumerate(world.calls) if r == robot), None)
    assert index is not None, f"{robot} has no method call to answer"
    call = world.calls[index][1]
    world.answer(index, given=Assignment(node, call.team if team is None else team)
                 if isinstance(call, CallAllocate) else Choice(node))


def hold(world: World, robot: str, seconds: float) -> None:
    """`seconds` of the continuation while `robot`'s method calls go unanswered (a slow
    service)."""
    until = world.now + seconds
    while world.advance(until, holding=robot):
        pass


def expect(world: World, robot: str, what: str, args: List[str]) -> None:
    engine = world.engines[robot]
    listed = [] if args == ["-"] else args
    if what == "running":
        assert world.nodes_running(robot) == sorted(listed), \
            f"{robot} runs {world.nodes_running(robot)}"
    elif what == "phase":
        assert engine.phase == args[0], f"{robot} is {engine.phase}"
    elif what == "failed":
        assert sorted(engine.failed) == sorted(listed), f"{robot} holds {sorted(engine.failed)}"
    elif what in ("event", "no-event"):
        fields = dict(arg.split("=", 1) for arg in args[1:])
        matching = [e for e in world.events(robot, args[0])
                    if all(_shown(getattr(e, k)) == v for k, v in fields.items())]
        shown = [(e.kind, e.node, e.cause) for e in world.events(robot)]
        if what == "event":
            assert matching, f"{robot} published no {' '.join(args)}: {shown}"
        else:
            assert not matching, f"{robot} published {matching[0]}"
    elif what in ("sends", "sends-no"):
        fields = dict(arg.split("=", 1) for arg in args[1:])
        to = fields.pop("to", None)
        matching = [f.msg for f in world.flights if f.sender == robot and
                    f.msg.kind == args[0] and to in (None, f.receiver) and
                    all(_shown(getattr(f.msg, k)) == v for k, v in fields.items())]
        shown = [(f.msg.kind, f.receiver) for f in world.flights if f.sender == robot]
        if what == "sends":
            assert matching, f"{robot} has no {' '.join(args)} in flight: {shown}"
        else:
            assert not matching, f"{robot} sends {matching[0]}"
    elif what == "knows":
        assert world.knowledge, "`knows` needs a world of robots-knowing"
        believed = world.knowing[robot].kb.value(args[0])
        assert believed == args[1], f"{robot}'s knowledge base has {args[0]} = {believed}"
    elif what == "halted":
        halt = world.halted.get(robot)
        assert halt is not None and halt.cause == args[0], f"{robot} halt: {halt}"
    else:
        raise ValueError(f"unknown expectation '{what}'")


def _shown(value: object) -> str:
    """A message field as a table writes it: a sequence comma-joined (empty: '')."""
    if isinstance(value, (tuple, list)):
        return ",".join(map(str, value))
    return str(value)


@pytest.mark.parametrize("path,first,steps", cases())
def test_rule(path, first, steps):
    world = None
    for number, words in steps:
        try:
            world = step(world, words)
        except AssertionError as failed:
            raise AssertionError(f"{path}:{number}: {' '.join(words)}: {failed}") from None
