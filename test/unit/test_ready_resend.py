"""A robot waiting at a barrier sends its READY again for READYs lost on the way, less
often the longer it waits (a retry period, doubled each time, never longer than a
heartbeat period), and not at all while, left out of that barrier, it waits to merge
back: at 32 robots a fixed 0.2 s made every waiting robot send five READYs a second,
each drawing a COMMIT from every teammate that had decided, and the team never took its
first decision in 600 s (bench scale 32, 2026-12-17)."""
import pytest

from bite.engine import Engine, EngineConfig
from bite.team.messages import COMMIT, HEARTBEAT, READY, Send, TeamMsg
from bite.sim.simulation import Simulation
from helpers import sample_plan

PLAN = sample_plan()
ROBOTS = ["robot1", "robot2", "robot3"]


def ready_times(config: EngineConfig, until: float) -> list:
    """When robot1 sends its first READY, over `until` s in which its teammates are
    heard at the same barrier but never send theirs (slow, not failed)."""
    engine = Engine("robot1", PLAN, ROBOTS, config)
    sent = [(0.0, a.msg) for a in engine.start(0.0)
            if isinstance(a, Send) and a.msg.kind == READY]
    barrier = sent[0][1].barrier
    now, step = 0.0, 0.01
    while now < until:
        now = round(now + step, 6)
        for peer in ROBOTS[1:]:
            engine.on_message(TeamMsg(sender=peer, kind=HEARTBEAT, barrier=barrier,
                                      stamp=now), now)
        sent += [(now, a.msg) for a in engine.on_tick(now)
                 if isinstance(a, Send) and a.msg.kind == READY]
    assert {m.barrier for _, m in sent} == {barrier}
    return [t for t, _ in sent]


def gaps(times: list) -> list:
    return [round(b - a, 2) for a, b in zip(times, times[1:])]


def test_the_wait_between_resends_doubles_up_to_a_heartbeat_period():
    config = EngineConfig(heartbeat_period=3.75, retry_period=0.2, failure_timeout=15.0,
                          startup_grace=60.0)
    times = ready_times(config, 14.0)
    assert gaps(times) == pytest.approx([0.2, 0.4, 0.8, 1.6, 3.2, 3.75, 3.75], abs=0.02)


def test_with_a_heartbeat_as_short_as_the_retry_period_the_wait_stays_one_period():
    """(bite.sim.simulation's defaults, with which its lossy links are tested: nothing changes)"""
    times = ready_times(EngineConfig(), 1.5)
    assert set(gaps(times)) <= {0.2, 0.21}, gaps(times)
    assert len(times) >= 7


@pytest.mark.parametrize("seed", [1, 3])
def test_a_robot_left_out_and_waiting_to_merge_back_does_not_draw_commits(seed):
    """A long one-way silence (robot4 does not hear robot2 for 30 s) with ROS's timing:
    robot4 is left out again and again and waits longer each time before it merges
    back. Meanwhile it does not repeat a READY its teammates have decided without it:
    each would be answered by a COMMIT from every one of them. (Measured: READYs and
    COMMITs in the 30 s were 439 and 448 before, 231 and 227 after.)"""
    config = EngineConfig(heartbeat_period=0.5, failure_timeout=2.0)
    sim = Simulation(PLAN, ["robot1", "robot2", "robot3", "robot4"], seed=seed,
                     time_scale=3, engine_config=config)
    kinds = []
    broadcast = sim._broadcast

    def counted(sender: str, msg: TeamMsg) -> None:
        if 10.0 <= sim.now <= 40.0:
            kinds.append((sender, msg.kind))
        broadcast(sender, msg)
    sim._broadcast = counted
    sim.cut("robot2", "robot4", 10.0, 40.0)
    assert sim.run(until=3000) and sim.halted_ok()
    readies = sum(1 for s, k in kinds if k == READY)
    commits = sum(1 for s, k in kinds if k == COMMIT)
    assert readies + commits <= 330, (readies, commits)
