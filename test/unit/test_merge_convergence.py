"""Merges end: a property of the simulated team on a link between two hosts that stalls.

A stalled TCP connection (a segment retransmitted again and again, a radio link holding
its queue while it is down) delays everything sent over it, in order, for seconds, and
then delivers it all at once. Here the link between the two hosts stalls one to three
times for 2 to 30 s, one way or both, drawn per seed, on a team of 4 or 6. The invariant
(docs/failures.md, "Merges end"): a merge generation is decided only with members heard
within the window, a member held failed takes part in the next one only once it is
heard again, and a robot that hears half its team finished without it finishes with
them rather than deciding alone. So, whatever the stalls:

- every robot halts ok, and the team heals (bite.sim.faults.healed_problems);
- the team merges at most MERGES_PER_STALL times per stall: each stall splits the team
  once, and it is whole again after the merge that follows (a merge that itself is
  caught by the next stall is one more);
- never two parts that each end the plan alone: a robot that ends the plan by its own
  decision does so before the first part's halt could reach it (the stall between them
  still holding it), never after.
"""
import random
from typing import Dict, List, Tuple

import pytest

from bite.team import causes
from bite.team.barriernames import parse_merge
from bite.sim.faults import Fault, healed_problems
from bite.sim.simulation import Simulation
from helpers import sample_plan

PLAN = sample_plan()
MERGES_PER_STALL = 2   # distinct merge barriers the team decides, per stall
DELIVERY = 1.0         # s: a halt heard once its stall ends, with time to act on it
# seed 171: host b hears host a, host a not host b for 30 s; before, host b's half,
# answered by the halted other half, decided alone and ended the plan a second time
SEEDS = [*range(15), 171]

Stall = Tuple[float, float, str]   # start, end, "ab" | "ba" | "both"


def drawn(seed: int) -> Tuple[List[str], List[str], List[Stall]]:
    """The team's two hosts and the stalls of one seed."""
    rng = random.Random(seed)
    names = [f"robot{i}" for i in range(1, rng.choice([4, 6]) + 1)]
    stalls, start = [], rng.uniform(3.0, 40.0)
    for _ in range(rng.randint(1, 3)):
        length = rng.uniform(2.0, 30.0)
        stalls.append((start, start + length, rng.choice(["ab", "ba", "both"])))
        start += length + rng.uniform(0.5, 20.0)
    half = len(names) // 2
    return names[:half], names[half:], stalls


def stalled_run(seed: int) -> Tuple[Simulation, List[str], List[Stall]]:
    host_a, host_b, stalls = drawn(seed)
    sim = Simulation(PLAN, host_a + host_b, seed=seed)
    for start, end, way in stalls:
        pairs = [(x, y) for x in host_a for y in host_b] if way != "ba" else []
        pairs += [(y, x) for x in host_a for y in host_b] if way != "ab" else []
        for sender, receiver in pairs:
            sim.stall(sender, receiver, start, end)
    assert sim.run(until=3600), "the team did not halt"
    return sim, host_a, stalls


def reaches(sender: str, receiver: str, when: float, host_a: List[str],
            stalls: List[Stall]) -> float:
    """When what `sender` sends `receiver` at `when` arrives, at the latest: the end of
    the stall that holds it, if any."""
    for start, end, way in stalls:
        a_to_b = sender in host_a and receiver not in host_a
        b_to_a = sender not in host_a and receiver in host_a
        if start <= when < end and ((way != "ba" and a_to_b) or (way != "ab" and b_to_a)):
            return end
    return when


def ends_alone_after_hearing(sim: Simulation, host_a: List[str],
                             stalls: List[Stall]) -> List[str]:
    """Robots that ended the plan by their own decision after another part's end of it
    had reached them."""
    joined = {t.robot for t in sim.trace if t.kind == "MERGE" and not t.node}
    last: Dict[str, Tuple[str, Tuple[str, ...]]] = {}
    for line in sim.trace:
        if line.kind == "DECISION":
            last[line.robot] = (line.barrier, tuple(line.team))
    enders = {name: robot.halted_at for name, robot in sim.robots.items()
              if robot.halted is not None and robot.halted.cause == causes.PLAN_FINISHED
              and name not in joined}
    wrong = []
    for name, ended in enders.items():
        for other, other_ended in enders.items():
            if last.get(other) != last.get(name) and other_ended < ended and \
                    ended > reaches(other, name, other_ended, host_a, stalls) + DELIVERY:
                wrong.append(f"{name} ended the plan at {ended:.1f} s, after {other}'s end "
                             f"at {other_ended:.1f} s had reached it")
    return wrong


@pytest.mark.parametrize("seed", SEEDS)
def test_merges_after_stalls_end_and_the_team_ends_the_plan_once(seed):
    sim, host_a, stalls = stalled_run(seed)
    assert sim.halted_ok(), [(n, r.halted) for n, r in sim.robots.items()]
    assert healed_problems(sim, [Fault("stall", tuple(host_a), s, e)
                                 for s, e, _ in stalls]) == []
    merges = {t.barrier for t in sim.trace
              if t.kind == "MERGE" and t.node and parse_merge(t.barrier) is not None}
    assert len(merges) <= MERGES_PER_STALL * len(stalls), (sorted(merges), stalls)
    assert ends_alone_after_hearing(sim, host_a, stalls) == []
