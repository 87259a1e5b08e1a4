"""The ROS master across a lossy link in the simulation (bite.sim.master): what one master
for two hosts costs the far host's robots, as bench/sim_vs_ros.py sets it beside the ROS
rows of one master."""
import random

from bite.team import causes
from bite.sim.faults import Fault
from bite.sim.links import LINUX_RTO_MAX
from bite.sim.master import SYN_TIMEOUT, MasterLink
from bite.sim.simulation import NetConfig, Simulation
from helpers import sample_plan

PLAN = sample_plan()
ROBOTS = ["robot1", "robot2", "robot3", "robot4"]
HOST_A, HOST_B = ("robot1", "robot2"), frozenset({"robot3", "robot4"})
NET = NetConfig(delay=0.001, jitter=0.001)


def run(master, loss, seed=1):
    sim = Simulation(PLAN, ROBOTS, seed=seed, net=NET, master=master)
    if loss:
        Fault("dropping", HOST_A, 0.0, 3600.0, loss).apply(sim)
    sim.run(until=3600.0)
    return sim


def test_a_clean_link_to_the_master_costs_nothing_and_the_run_is_the_one_without_it():
    alone = run(None, 0.0)
    with_master = run(MasterLink(HOST_B, 0.0), 0.0)
    assert [str(t) for t in with_master.trace] == [str(t) for t in alone.trace]


def test_a_call_waits_as_tcp_resends_and_only_the_far_host_pays():
    master = MasterLink(HOST_B, 0.3, rto_max=LINUX_RTO_MAX)
    rng = random.Random(5)
    waits = [master.call(rng) for _ in range(2000)]
    assert min(waits) == 0.0, "most calls lose nothing"
    assert any(w >= SYN_TIMEOUT for w in waits), "a lost SYN waits a second at least"
    assert sum(w > 0 for w in waits) > len(waits) / 2, "at 30 % most calls lose a packet"
    state = rng.getstate()
    assert master.start_delays(HOST_A, rng) == {} and master.spawn_delay("robot2", rng) == 0
    assert rng.getstate() == state, "the master's host draws nothing"
    capped = MasterLink(HOST_B, 0.6, rto_max=1.0)
    assert all(w < 200 for w in (capped.call(random.Random(s)) for s in range(50)))


def test_with_one_master_across_a_lossy_link_the_far_robots_start_late_and_it_costs():
    """robots 3-4 register across 30 % loss: they start after robots 1-2 and every
    behaviour they start runs late, so the mission takes longer than over the same
    datagram link with a master per host (none in the way); the team still ends."""
    per_host = run(None, 0.3)
    one_master = run(MasterLink(HOST_B, 0.3), 0.3)
    first = {r: one_master.robots[r].first_started for r in ROBOTS}
    assert min(first[r] for r in HOST_B) > max(first[r] for r in HOST_A) == 0.0
    ends = [max(r.halted_at for r in sim.robots.values()) for sim in (per_host, one_master)]
    assert ends[1] > ends[0]
    assert all(r.halted is not None and r.halted.cause == causes.PLAN_FINISHED
               for r in one_master.robots.values())


def test_bite_sim_one_master_runs_the_sample_and_says_what_it_needs(capsys):
    """The README's command as typed (`bite_sim --robots 4 --udp-loss 0.3 --one-master`),
    then the flag without a lossy link."""
    from bite.tools.sim import main
    assert main(["--robots", "4", "--udp-loss", "0.3", "--one-master"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-1].startswith("OK: 4 robots") and "--- robot4" in out
    assert main(["--robots", "4", "--one-master", "--quiet"]) == 2
    assert "--one-master needs a lossy link" in capsys.readouterr().out


def test_a_far_robot_killed_before_it_started_never_starts():
    sim = Simulation(PLAN, ROBOTS, seed=1, net=NET,
                     master=MasterLink(HOST_B, 0.3))
    Fault("dropping", HOST_A, 0.0, 3600.0, 0.3).apply(sim)
    sim.kill("robot4", 0.0)
    sim.run(until=3600.0)
    assert [t.kind for t in sim.trace if t.robot == "robot4"] == ["KILLED"]
    assert not sim.robots["robot4"].alive
