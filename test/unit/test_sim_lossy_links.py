"""Two hosts (two robots each; three for the 40 % test), the link between them lossy,
in the simulation: what
test/ros/test_netns.py does with `nft` on ROS, here with the team topic's TCP connections
modelled (bite.sim.links' `lossy`: nothing is lost, a lost packet stalls its connection for
a retransmission timeout, the same for its first 6 tries and then doubling, up to 1 s as
bite.ros.link.sockets sets them on Linux 6.15 and later). A stall of seconds is common, and
a failure detector with a fixed timeout takes stall after stall for a death; the team
re-allocates and merges over and over. With timeouts that follow the link, a teammate others still hear not taken for dead (bite.engine.liveness), and its READYs
sent on by those who hear it (bite.engine.relay), the team finishes the plan as one team
at 20 and 30 %, and within a bound at 40 %."""
import pytest

from bite.team import causes
from bite.sim.faults import Fault
from bite.sim.simulation import NetConfig, Simulation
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


def how_it_ended(sim):
    """None when every robot finished the plan with one last decision, all of them in it;
    else what each robot did last."""
    last = {}
    for line in sim.trace:
        if line.kind == "DECISION":
            last[line.robot] = (line.barrier, line.team)
    halts = {n: (r.halted.cause if r.halted else r.engine.phase)
             for n, r in sim.robots.items()}
    decisions = set(last.values())
    if set(halts.values()) == {causes.PLAN_FINISHED} and len(decisions) == 1 and \
            set(next(iter(decisions))[1]) == set(sim.robots):
        return None
    return halts, last


@pytest.mark.parametrize("seeds", seed_parts(100, 20))
@pytest.mark.parametrize("loss", [0.2, 0.3])
def test_every_robot_finishes_the_plan_as_one_team_across_a_lossy_link(loss, seeds):
    # (bite_sim --robots 4 --delay 1 --tcp-loss L --seed S replays a seed. With Linux's
    # defaults, as rospy leaves them, --tcp-linear-retries 0 --tcp-rto-max 120, seed 88
    # at 30 % ends with robot3 left out of host a's last vote: declared failed for a 2 s
    # silence of every connection from host b, 3 s before it. A kernel older than 6.15
    # gives linear timeouts alone, which this model makes look better than they were on
    # the wire: bench/netns_stalls.py, 30 %)
    bad = [(seed, ended) for seed in seeds
           if (ended := how_it_ended(run(seed, loss))) is not None]
    assert bad == []


# virtual s: the bound README states; the slowest of bench/lossy.py's 300 runs at 40 %
# (4, 6 and 8 robots) took 662 s, 12.9 times its clean run, with Linux's retransmission
# timeouts; 89 s (1.12 times) with those bite.ros.link.sockets sets
LIMIT_40 = 900.0


@pytest.mark.parametrize("seed", range(3, 9))
def test_at_40_percent_loss_six_robots_end_the_plan_within_a_bound(seed):
    """Before vouching (bite.engine.liveness), seeds 3-5 of this ran the full 3600 s, deciding
    thousands of times and never getting through the plan; they take 72-78 s now."""
    robots = [f"robot{i}" for i in range(1, 7)]
    sim = Simulation(PLAN, robots, seed=seed)
    Fault("lossy", tuple(robots[:3]), 0.0, 3600.0, 0.4).apply(sim)
    assert sim.run(until=LIMIT_40), f"not halted within {LIMIT_40} s"
    assert sim.halted_ok(), {n: r.halted for n, r in sim.robots.items()}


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
