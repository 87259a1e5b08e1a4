"""A generated mission (bite.missions.generate) on simulated robots, and its check against the
reference interpreter (bite.missions.reference).

The same engine and knowledge base as on ROS run the mission in `bite.sim.simulation`: its
behaviours are BehaviorBase classes made from each node's writes and delay, its
allocation and vote methods the mission's strategies. What each robot started, in
order, with which team and params, is read from the trace and compared with the
reference; so are the halts, and a consistent mission must show no FAILURE and no
DISAGREEMENT at all.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional

from bite.behaviorbase import BehaviorBase
from bite.engine import EngineConfig
from bite.knowledge.facts import TRUE
from bite.missions.generate import STEP, Mission, NodeSpec
from bite.missions.reference import ReferenceRun, Run, run_reference
from bite.sim.simulation import NetConfig, Simulation, TraceLine
from bite.team.eventkinds import DISAGREEMENT, FAILURE, START

# Three networks the property tests run every mission on: clean but jittery; lossy,
# duplicating and reordering; slow and reordering.
NETWORKS = (
    NetConfig(delay=0.002, jitter=0.002),
    NetConfig(delay=0.003, jitter=0.004, drop=0.1, duplicate=0.05),
    NetConfig(delay=0.02, jitter=0.02, drop=0.05, duplicate=0.1),
)
# Heartbeats every 0.2 s, failure after 2 s of silence: on a network that loses one
# copy in ten, 0.5 s (ROS's period, where TCP loses nothing) would lose four in a row
# somewhere in a few hundred missions and declare a live robot failed.
MISSION_CONFIG = EngineConfig(heartbeat_period=0.2, failure_timeout=2.0)


class Scripted(BehaviorBase):
    """A generated node's behaviour: its start writes at once, then its termination
    keys after its delay."""

    spec: NodeSpec

    def run(self) -> None:
        for key, value in self.spec.writes:
            self.update(key, value)
        if self.spec.delay is not None and self.sleep(self.spec.delay):
            for key in self.spec.termconds:
                self.update(key, TRUE)


def behaviors(mission: Mission) -> Dict[str, type]:
    return {node.behavior: type(node.behavior, (Scripted,), {"spec": node})
            for node in mission.nodes}


@dataclass
class SimRun:
    sim: Simulation
    runs: Dict[str, List[Run]]
    halted: Dict[str, bool]
    finished: bool

    def events(self, kind: str) -> List[TraceLine]:
        return self.sim.lines(kind=kind)


def simulate(mission: Mission, net_seed: int, net: NetConfig,
             reference: Optional[ReferenceRun] = None) -> SimRun:
    """Run `mission` in the simulation on `net` until every robot halted or, for a
    mission that does not end, well past the reference's last event."""
    reference = reference or run_reference(mission)
    robots = tuple(sorted(mission.robots))
    sim = Simulation(mission.plan(), robots, seed=net_seed, net=net,
                     behaviors=behaviors(mission), engine_config=MISSION_CONFIG,
                     methods=dict(mission.methods))
    sim.write(robots[0], mission.initial)
    until = reference.end + 5.0 + STEP * reference.decisions
    finished = sim.run(until=until)
    runs = {r: [(t.node, t.team, t.params) for t in sim.lines(r, START)] for r in robots}
    halted = {r: sim.robots[r].halted is not None and sim.robots[r].halted.ok
              for r in robots}
    return SimRun(sim, runs, halted, finished)


def differences(mission: Mission, net_seed: int, net: NetConfig) -> List[str]:
    """Where the simulated run of a consistent mission departs from the reference."""
    reference = run_reference(mission)
    got = simulate(mission, net_seed, net, reference)
    problems = []
    for robot in sorted(mission.robots):
        if got.runs[robot] != reference.runs[robot]:
            problems.append(f"{robot} ran {got.runs[robot]}, the reference "
                            f"{reference.runs[robot]}")
        if got.halted[robot] != reference.halted[robot]:
            problems.append(f"{robot} halted ok: {got.halted[robot]}, in the reference: "
                            f"{reference.halted[robot]}")
    for kind in (FAILURE, DISAGREEMENT):
        problems += [f"{line.robot}: {kind} {line.detail}" for line in got.events(kind)]
    return problems


def disagreement_problems(got: SimRun, traitor: str) -> List[str]:
    """What is wrong in the run of a mission whose methods disagree, where `traitor`
    answers differently: every robot involved reports the disagreement, each report
    names the traitor and is answered by one from the robot it names, nobody is taken
    for failed, and the robots that halted halted ok."""
    reports = got.events(DISAGREEMENT)
    problems = []
    if not reports:
        problems.append("nobody reported a DISAGREEMENT")
    if reports and traitor not in {line.robot for line in reports}:
        problems.append(f"{traitor}, whose answer differed, reported no DISAGREEMENT")
    for line in reports:
        if traitor not in (line.robot, line.peer):
            problems.append(f"{line.robot}: DISAGREEMENT without {traitor}: {line.detail}")
        if not any(r.robot == line.peer and r.peer == line.robot and
                   r.barrier == line.barrier for r in reports):
            problems.append(f"{line.robot} reported a disagreement with {line.peer} at "
                            f"{line.barrier}, {line.peer} did not")
    problems += [f"{line.robot}: FAILURE {line.detail}" for line in got.events(FAILURE)]
    problems += [f"{r} halted not ok: {got.sim.robots[r].halted}" for r in got.sim.robots
                 if got.sim.robots[r].halted is not None and not got.halted[r]]
    return problems
