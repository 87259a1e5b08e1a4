"""Random valid plans on random faulty networks: every robot halts, all members agree."""
import random

from hypothesis import given, settings, strategies as st

from bite.behaviorbase import BehaviorBase
from bite.plan.model import Plan, PlanNode
from bite.sim.simulation import NetConfig, Simulation
from bite.runs.story import check_agreement

ALLOCATE = ["allocate_all", "allocate_separate", "allocate_half"]


@st.composite
def plans(draw):
    """A random plan: node i>0 is a child or a follower of an earlier node (no cycles).
    Root-level nodes always have a termination condition so the team can halt."""
    size = draw(st.integers(2, 7))
    parent = {0: None}
    after = {}
    for i in range(1, size):
        j = draw(st.integers(0, i - 1))
        if draw(st.booleans()):
            parent[i] = j
        else:
            parent[i] = parent[j]
            after[i] = j
    children = {i: [c for c in range(size) if parent.get(c) == i and c not in after]
                for i in range(size)}
    followers = {i: [f for f, j in after.items() if j == i] for i in range(size)}
    nodes = {}
    for i in range(size):
        root_level = parent[i] is None
        term = (f"done{i}",) if root_level or draw(st.booleans()) else ()
        pre = draw(st.sampled_from([(), ("go",), ("never",)])) if i in after else ()
        nodes[f"n{i}"] = PlanNode(
            name=f"n{i}", behavior="Timer",
            allocate_method=draw(st.sampled_from(ALLOCATE)) if children[i] else "",
            vote_method="vote" if followers[i] else "", preconds=pre, termconds=term)
    return Plan(nodes=nodes, root="n0",
                children={f"n{i}": tuple(f"n{c}" for c in children[i]) for i in range(size)},
                followers={f"n{i}": tuple(f"n{f}" for f in followers[i])
                           for i in range(size)})


class Timer(BehaviorBase):
    """Sets 'go' at once and its node's termination condition (done<i> of node n<i>)
    after a random delay, drawn from the run's seed and its entry."""

    def run(self):
        self.update("go", "True")
        rng = random.Random(f"{self.getParam('/bite/seed')}:{self.robotName}:{self.entry}")
        if self.sleep(rng.uniform(0.5, 20.0)):
            self.update(f"done{self.node[1:]}", "True")


def test_random_plans_halt_with_agreement():
    """Random plans, team sizes and lossy networks: every robot halts ok, the trace
    agrees, nothing is left running; and the plans made the team decide things (else
    the property would hold of nothing)."""
    decisions = []

    @given(plans(), st.integers(2, 6), st.integers(0, 10_000),
           st.floats(0.0, 0.25), st.floats(0.0, 0.2), st.floats(0.0005, 0.01))
    @settings(max_examples=80)
    def halts_with_agreement(plan, n, seed, drop, duplicate, jitter):
        robots = [f"r{i}" for i in range(n)]
        net = NetConfig(delay=0.003, jitter=jitter, drop=drop, duplicate=duplicate)

        sim = Simulation(plan, robots, seed=seed, net=net, behaviors={"Timer": Timer})
        assert sim.run(until=5000), "every robot halts"
        assert sim.halted_ok()
        assert check_agreement(sim.trace) == []
        for name in robots:
            assert sim.robots[name].engine.running == {}
        decisions.append(len(sim.lines(kind="DECISION")))

    halts_with_agreement()
    assert decisions and max(decisions) >= 10 and sum(decisions) / len(decisions) > 2
