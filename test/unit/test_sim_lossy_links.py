"""Two hosts of two robots each, the link between them lossy, in the simulation: what
test/ros/test_netns.py does with `nft` on ROS, here with rospy's TCP connections modelled
(bite.sim's `lossy`: nothing is lost, a lost packet stalls its connection for a
retransmission timeout that doubles at each loss in a row). At 20 % loss a stall of
seconds is common, and a failure detector with a fixed timeout takes stall after stall
for a death; the team re-allocates and merges over and over. With timeouts that follow
the link (bite.liveness) the team finishes the plan."""
import pytest

from bite import causes
from bite.faults import Fault
from bite.sim import NetConfig, Simulation
from helpers import sample_plan
from sweeps import seed_parts

PLAN = sample_plan()
ROBOTS = ["robot1", "robot2", "robot3", "robot4"]
HOST_A = ("robot1", "robot2")
NET = NetConfig(delay=0.001, jitter=0.001)   # one machine's veth pair (bite_sim --delay 1)


def run(seed, loss, until=1000.0):
    sim = Simulation(PLAN, ROBOTS, seed=seed, net=NET)
    Fault("lossy", HOST_A, 0.0, until, loss).apply(sim)
    sim.run(until=until)
    return sim


@pytest.mark.parametrize("seeds", seed_parts(100, 20))
@pytest.mark.parametrize("loss", [0.2, 0.3])
def test_every_robot_finishes_the_plan_across_a_lossy_link(loss, seeds):
    bad = []
    for seed in seeds:
        sim = run(seed, loss)
        halts = {n: (r.halted.cause if r.halted else r.engine.phase)
                 for n, r in sim.robots.items()}
        if set(halts.values()) != {causes.PLAN_FINISHED}:
            bad.append((seed, halts))   # bite_sim --robots 4 --delay 1 --tcp-loss L --seed S
    assert bad == []


def test_a_second_stall_of_the_same_link_is_not_taken_for_a_death():
    """robot1 is cut off from the rest, both ways, twice for 3 s, 10 s apart, as a
    stalling link silences it: the first silence is declared a failure (the set timeout
    is 2 s) and healed; the second is not a failure, and the team goes on."""
    sim = Simulation(PLAN, ROBOTS, seed=1, net=NET)
    for start in (20.0, 30.0):
        Fault("two-way", ("robot1",), start, start + 3.0).apply(sim)
    assert sim.run(until=1000) and sim.halted_ok()
    failures = [t for t in sim.lines(kind="FAILURE") if t.team == ("robot1",)]
    assert failures and all(20.0 < t.time < 23.5 for t in failures), \
        [(t.robot, round(t.time, 1)) for t in failures]
    assert not [t for t in sim.lines(kind="FAILURE") if t.time > 23.5]
