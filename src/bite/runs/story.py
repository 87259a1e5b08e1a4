"""What a correct run of the sample mission looks like, checked from its events.

The same checks read a simulation's trace and a bag recorded on ROS (`bite.runs.bagtrace`), so
"the sample halts with the expected story" means one thing everywhere. Events are any
objects with `robot`, `kind`, `node`, `team`, `params` and `detail` attributes.
"""
from __future__ import annotations

from collections import defaultdict
from typing import Dict, Iterable, List, Sequence, Set, Tuple

from bite.team import causes
from bite.team.barriernames import NEXT, kind_of
from bite.team.eventkinds import DECISION, HALT, START, STOP

Triple = Tuple[str, Tuple[str, ...], str]

# bite_mission counts a robot whose main node has not shown up this long after the
# mission began as never come up (its roslaunch could not reach the master), and ends
# the mission once the others halted; bench/lossy.py judges a simulated run alike
STARTUP = 30.0


def sample_starts(robot: str, team: Sequence[str], rounds: int = 2) -> List[Triple]:
    """The START sequence the sample mission gives `robot` in a team of 2 or more."""
    ordered = tuple(sorted(team))
    half = max(1, len(ordered) // 2)
    left, right = ordered[:half], ordered[half:]
    one_round: List[Triple] = [("initialize", ordered, ""),
                               ("move_to_destination", ordered, ""),
                               ("patrol", ordered, "")]
    if robot == ordered[0]:
        one_round.append(("wait_for_information", ordered[:1], ""))
    else:
        one_round.append(("search_enemy", ordered[1:], ""))
    one_round.append(("attack", ordered, ""))
    if robot in left:
        one_round.append(("attack_from_side", left, "left"))
    else:
        one_round.append(("attack_from_side", right, "right"))
    return one_round * rounds


def starts_of(events: Iterable[object], robot: str) -> List[Triple]:
    return [(e.node, tuple(e.team), e.params) for e in events
            if e.robot == robot and e.kind == START]


def check_sample(events: Sequence[object], team: Sequence[str]) -> List[str]:
    """Problems with a whole-team run of the sample (empty when the story is exact)."""
    problems = []
    for robot in sorted(team):
        got = starts_of(events, robot)
        want = sample_starts(robot, team)
        if got != want:
            problems.append(f"{robot}: started {_show(got)}, expected {_show(want)}")
        kinds = [e.kind for e in events if e.robot == robot]
        if HALT not in kinds:
            problems.append(f"{robot}: never halted")
        elif kinds[-1] != HALT and any(k == START for k in
                                         kinds[kinds.index(HALT):]):
            problems.append(f"{robot}: started something after HALT")
    problems.extend(check_agreement(events))
    problems.extend(check_balanced(events))
    return problems


def attack_rounds(events: Iterable[object], robot: str) -> int:
    return sum(1 for e in events if e.robot == robot and e.kind == START
               and e.node == "attack")


def check_agreement(events: Iterable[object]) -> List[str]:
    """At every barrier all deciders agree: a vote's outcome (a follower, or none) is the
    same for every member; an allocation gives each chosen sub-team one entry, and "no
    child qualifies" is unanimous."""
    decided: Dict[str, Dict[str, object]] = defaultdict(dict)
    for e in events:
        if e.kind != DECISION or not e.barrier:
            continue
        barrier = e.barrier
        none = e.cause in causes.NO_NEW_ENTRY
        decided[barrier][e.robot] = "none" if none else (e.node, tuple(e.team), e.params)
    problems = []
    for barrier, by_robot in decided.items():
        outcomes = set(by_robot.values())
        if kind_of(barrier) == NEXT and len(outcomes) > 1:
            problems.append(f"vote {barrier}: members decided differently: {by_robot}")
            continue
        if "none" in outcomes and len(outcomes) > 1:
            problems.append(f"allocation {barrier}: some found no child: {by_robot}")
            continue
        for robot, triple in by_robot.items():
            if triple == "none":
                continue
            for member in triple[1]:
                other = by_robot.get(member)
                if other is not None and other != triple:
                    problems.append(f"barrier {barrier}: {robot} chose {triple}, "
                                    f"its teammate {member} chose {other}")
    return problems


def check_balanced(events: Iterable[object]) -> List[str]:
    """Every START is matched by a STOP before the robot halted: nothing left running."""
    running: Dict[str, Set[Tuple[str, str]]] = defaultdict(set)
    problems = []
    for e in events:
        key = (e.node, e.params)
        entry = getattr(e, "entry", "") or key
        if e.kind == START:
            running[e.robot].add(entry)
        elif e.kind == STOP:
            running[e.robot].discard(entry)
        elif e.kind == HALT and running[e.robot]:
            problems.append(f"{e.robot}: halted with {sorted(map(str, running[e.robot]))} "
                            "still running")
    return problems


def _show(triples: Sequence[Triple]) -> str:
    return " -> ".join(n + (f"({p})" if p else "") for n, _t, p in triples) or "nothing"
