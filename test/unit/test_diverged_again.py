"""A teammate declared failed for staying at another barrier, and readmitted when its next
heartbeat is heard, is judged afresh from its readmission: if it stays elsewhere it is
declared failed again two failure timeouts later, not at once at every heartbeat (at 32
robots on two cores, 1089 FAILURE and 1024 READMIT events in two minutes, each with a
heartbeat to the whole team: bench scale 32, 2026-12-17)."""
from bite.team import causes
from bite.engine import MONITORING, Engine, EngineConfig
from bite.engine.liveness import DIVERGED
from bite.team.messages import HEARTBEAT, READY, EngineEvent, Send, TeamMsg
from helpers import sample_plan

ROBOTS = ["robot1", "robot2", "robot3"]


def test_a_readmitted_teammate_still_elsewhere_is_declared_failed_once_per_two_timeouts():
    config = EngineConfig()
    engine = Engine("robot1", sample_plan(), ROBOTS, config)
    mine = [a.msg for a in engine.start(0.0) if isinstance(a, Send) and a.msg.kind == READY][0]
    engine.on_message(TeamMsg(sender="robot3", kind=READY, barrier=mine.barrier,
                              team=tuple(ROBOTS)), 0.01)
    now, until, events = 0.0, 20.0, []
    while now < until:
        now = round(now + 0.1, 3)
        out = engine.on_message(TeamMsg(sender="robot2", kind=HEARTBEAT, phase=MONITORING,
                                        barrier="expand:elsewhere", stamp=now), now)
        out += engine.on_message(TeamMsg(sender="robot3", kind=HEARTBEAT, phase=MONITORING,
                                         barrier=mine.barrier, stamp=now), now)
        out += engine.on_tick(now)
        events += [(now, e.kind, e.cause) for e in out
                   if isinstance(e, EngineEvent) and e.kind in ("FAILURE", "READMIT")]
    failures = [t for t, kind, cause in events
                if kind == "FAILURE" and cause == causes.ROBOT_DIVERGED]
    assert failures, "robot2 never reaches robot1's barrier: it is declared failed"
    # (before: 118 declarations in these 20 s, one every heartbeat from the second on)
    assert len(failures) <= until / (DIVERGED * config.failure_timeout) + 1, events
    assert all(b - a >= DIVERGED * config.failure_timeout - 0.2
               for a, b in zip(failures, failures[1:])), failures
    readmits = [t for t, kind, _ in events if kind == "READMIT"]
    assert len(readmits) >= len(failures) - 1, "it is heard: readmitted each time"
