"""The ROS master across a lossy link, as the simulation's robots feel it.

Why: with one master for a team on two hosts, the far host's nodes call it over TCP
across the link: the far host's roslaunch (it asks whether the master runs and uploads
the launch's parameters before it starts any node), then each main node's start-up
(registration, parameters, its topics and services), and every behaviour process it
starts (rospy's registration, the behaviour's parameters). On ROS at 30 % loss each way this, not the team channel, costs most of a
run (bench/RESULTS.md: 2.9x the clean run with one master, 1.1x with one per host), so a
simulation without it predicted a link that does not exist.

Each call is one XMLRPC request on a connection of its own (rosmaster answers HTTP/1.0,
which closes after each answer): a handshake whose SYN and SYN-ACK each cross the link
once, resent after Linux's initial timeout (1 s, doubled at each loss), then the request
and the answer, each resent after the least retransmission timeout (0.2 s, doubled), both
timeouts at most `rto_max` (bite's cap, or Linux's 120 s). How many calls each makes is
`launch_calls` (the far host's roslaunch, once: its nodes all wait for them; a call of
more than LAUNCH_TIMEOUT makes roslaunch give up, and test_netns's shell launches it
again with `--wait`, which asks the master until it answers), `start_calls` (each main
node's) and `spawn_calls` (each behaviour's), fitted to the ROS rows
(bench/sim_vs_ros.py writes both side by side; bench/PROFILE.md says with which figures
and where they still differ).
"""
from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Dict, FrozenSet, Iterable

from bite.sim.links import LINUX_RTO_MAX, RTO_MIN

SYN_TIMEOUT = 1.0   # Linux's TCP_TIMEOUT_INIT: a handshake's first retransmission
LAUNCH_TIMEOUT = 5.0   # roslaunch's socket timeout for its calls: one longer, it gives up
RELAUNCH = 2.0      # test_netns's shell launches again after 1 s; roslaunch starts in ~1 s


@dataclass(frozen=True)
class MasterLink:
    """Robots in `far` reach the master across a link that loses each packet with `loss`
    (each way)."""

    far: FrozenSet[str]
    loss: float
    # Calls in a row, fitted (bench/sim_vs_ros.py, udp with one master at 30 and 40 %
    # each way: 2.9x and 1.5x the clean run on ROS; bench/PROFILE.md), not counted: a
    # node makes many more, but most in parallel threads or on one connection, and a
    # pre-started launcher has made its own before it is assigned. The launch's 8 give
    # host b's nodes a start 20 s to 5 min late at 40 %, as ROS's logs show (18-214 s).
    launch_calls: int = 8     # the far host's roslaunch's, before it starts any node
    start_calls: int = 3      # a main node's, before its engine starts
    spawn_calls: int = 5      # a behaviour start's, before the behaviour runs
    rto_max: float = LINUX_RTO_MAX

    def call(self, rng: random.Random) -> float:
        """Seconds one call to the master takes beyond the network's delay (none on a
        clean link, which draws nothing: the run is the one without a master)."""
        if self.loss <= 0.0:
            return 0.0
        waited, timeout = 0.0, SYN_TIMEOUT
        while rng.random() < self.loss or rng.random() < self.loss:   # SYN, SYN-ACK
            waited += timeout
            timeout = min(2 * timeout, self.rto_max)
        for _crossing in ("request", "answer"):
            timeout = RTO_MIN
            while rng.random() < self.loss:
                waited += timeout
                timeout = min(2 * timeout, self.rto_max)
        return waited

    def calls(self, count: int, rng: random.Random) -> float:
        """Seconds `count` calls made one after the other take."""
        return sum(self.call(rng) for _ in range(count))

    def launch_delay(self, rng: random.Random) -> float:
        """Seconds until the far host's roslaunch has made its calls: each try gives up
        at a call that takes LAUNCH_TIMEOUT; the next starts RELAUNCH later and first
        asks the master until it answers (`roslaunch --wait`: one more call, however
        long)."""
        waited, made = 0.0, 0
        while made < self.launch_calls:
            call = self.call(rng)
            if call >= LAUNCH_TIMEOUT:
                waited, made = waited + LAUNCH_TIMEOUT + RELAUNCH + self.call(rng), 0
                continue
            waited, made = waited + call, made + 1
        return waited

    def start_delays(self, robots: Iterable[str], rng: random.Random) -> Dict[str, float]:
        """How late each far robot's main node starts (those on the master's host are
        not named): after its roslaunch's calls, which all of them wait for, its own."""
        far = [robot for robot in robots if robot in self.far]
        if not far:
            return {}
        launch = self.launch_delay(rng)
        return {robot: launch + self.calls(self.start_calls, rng) for robot in far}

    def spawn_delay(self, robot: str, rng: random.Random) -> float:
        """How much later `robot`'s behaviour runs than without the link (0 near)."""
        return self.calls(self.spawn_calls, rng) if robot in self.far else 0.0
