"""Counterexamples a person can read and run again: the steps from a world's start to
a violation, shortened to the fewest that still break the same property, written as a
text file that `bite_sim --replay FILE` runs.

A trace file:

    # bite_explore: one team: robot3 ended method_failed
    plan /path/to/plan.xml
    robots robot1 robot2 robot3
    methods standard
    knowledge off
    property one team
    step deliver 3 | deliver robot3->robot1 READY next:a3e66a1dc337
    step tick robot1 | tick robot1

Each step is the explorer's own (verb and argument, bite.explore.steps) and what it
did in words; a replay takes the step and checks the words still fit (the same plan and
engine lead to the same states, so they do; a changed engine says where it parted).
Shortening replays by the words alone: a step whose words fit no choice any more is
left out, and whatever the shorter list then does is what it means.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, List, Optional, Sequence, Tuple

from bite.explore.explorer import all_choices
from bite.explore.properties import liveness, safety
from bite.explore.steps import Step, describe, take
from bite.explore.world import World

Found = Optional[Tuple[str, str]]      # (property, what), as the properties say it


class TraceError(ValueError):
    """A trace file that cannot be read, or does not fit the plan and engine."""


@dataclass(frozen=True)
class Trace:
    plan: str                        # the plan.xml the world ran
    robots: Tuple[str, ...]
    prop: str                        # the property broken
    detail: str
    steps: Tuple[Tuple[Step, str], ...]    # each step and its words
    methods: str = "standard"        # or "any": every answer the contract allows
    knowledge: bool = False          # the robots ran their knowledge bases

    def text(self) -> str:
        lines = [f"# bite_explore: {self.prop}: {self.detail}", f"plan {self.plan}",
                 f"robots {' '.join(self.robots)}", f"methods {self.methods}",
                 f"knowledge {'on' if self.knowledge else 'off'}", f"property {self.prop}"]
        lines += [f"step {verb} {arg} | {words}" for (verb, arg), words in self.steps]
        return "\n".join(lines) + "\n"


def parse(text: str, name: str = "trace") -> Trace:
    """A trace file's text; TraceError naming the line that is wrong."""
    fields = {"plan": "", "robots": "", "property": "", "methods": "standard",
              "knowledge": "off"}
    steps: List[Tuple[Step, str]] = []
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        head, _space, rest = line.partition(" ")
        if head == "step":
            taken, bar, words = rest.partition(" | ")
            verb, _space, arg = taken.strip().partition(" ")
            if not bar or not verb or not arg:
                raise TraceError(f"{name}:{number}: a step is 'step VERB ARG | WORDS'")
            steps.append(((verb, arg), words.strip()))
        elif head in fields:
            fields[head] = rest.strip()
        else:
            raise TraceError(f"{name}:{number}: unknown line '{head}' (plan, robots, "
                             "methods, knowledge, property, step)")
    if not fields["plan"] or len(fields["robots"].split()) < 2:
        raise TraceError(f"{name}: a trace names its plan and two or more robots")
    if fields["methods"] not in ("standard", "any"):
        raise TraceError(f"{name}: methods is 'standard' or 'any'")
    if fields["knowledge"] not in ("on", "off"):
        raise TraceError(f"{name}: knowledge is 'on' or 'off'")
    return Trace(fields["plan"], tuple(fields["robots"].split()), fields["property"], "",
                 tuple(steps), fields["methods"], fields["knowledge"] == "on")


def replay(start: World, steps: Sequence[Tuple[Step, str]],
           each: Optional[Callable[[World, str], None]] = None) -> Tuple[World, Found]:
    """The steps taken in a copy of `start`, each checked to say what it said, and the
    first safety property broken on the way (or an exception); `each` is told every
    step after it is taken. TraceError when a step does not fit."""
    world = start.copy()
    for number, (step, words) in enumerate(steps, 1):
        try:
            said = describe(world, step)
        except (IndexError, ValueError, AssertionError) as error:
            raise TraceError(f"step {number} ({words}) does not fit: {error}") from error
        if said != words:
            raise TraceError(f"step {number}: the trace says '{words}', here it is "
                             f"'{said}' (another plan or engine)")
        try:
            take(world, step)
        except Exception as error:  # noqa: BLE001 - what the explorer reports too
            return world, ("no exception", f"{type(error).__name__}: {error}")
        if each is not None:
            each(world, words)
        broken = safety(world)
        if broken is not None:
            return world, broken
    return world, None


def shorten(start: World, steps: Sequence[Tuple[Step, str]], prop: str,
            horizon: float, in_order: bool = False
            ) -> Tuple[Tuple[Tuple[Step, str], ...], Found]:
    """The fewest of `steps` (each left out in turn, again until none can be) after
    which `prop` is still broken, and what it says then (`in_order`: only deliveries
    each link's order allows)."""
    kept = list(_by_words(start, [w for _s, w in steps], in_order))
    found = _breaks(start, kept, prop, horizon)
    if found is None:          # the trace as found did not break it: keep it whole
        return tuple(steps), None
    shrunk = True
    while shrunk:
        shrunk = False
        for index in range(len(kept)):
            trial = _by_words(start, [w for _s, w in kept[:index] + kept[index + 1:]],
                              in_order)
            got = _breaks(start, trial, prop, horizon)
            if got is not None:
                kept, found, shrunk = trial, got, True
                break
    return tuple(kept), found


def _by_words(start: World, words: Sequence[str],
              in_order: bool = False) -> List[Tuple[Step, str]]:
    """The steps whose words are `words`, found in turn among the choices of each
    state (one that fits none is left out)."""
    world = start.copy()
    taken: List[Tuple[Step, str]] = []
    for said in words:
        step = next((s for s in all_choices(world, in_order)
                     if describe(world, s) == said), None)
        if step is None:
            continue
        try:
            take(world, step)
        except Exception:  # noqa: BLE001 - the step is kept; the check says what it did
            taken.append((step, said))
            break
        taken.append((step, said))
    return taken


def _breaks(start: World, steps: Sequence[Tuple[Step, str]], prop: str,
            horizon: float) -> Found:
    world, found = replay(start, steps)
    if found is None:       # broken on the way to the end of the fair continuation?
        found = liveness(world, horizon)
    return found if found is not None and found[0] == prop else None
