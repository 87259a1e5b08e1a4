"""Real links between hosts: two network namespaces on this machine, joined by a veth pair.

Host a holds the ROS master and robots 1 and 2, host b robots 3 and 4; every node gets
its host's ROS_IP, so team traffic crosses the veth link as it would cross a network.
The 4-robot sample runs across them three times over the team topic: on a clean link (the story is exact),
and, where the four must finish as one team, with 20 % of the packets that cross the link dropped on the way into each host
(nftables: this kernel has no netem), and with the link down for 5 s mid-mission (the team splits, heals and
finishes as one team; a robot a stall kept out of the last decisions may finish apart,
as designed, never two halves); and once over datagrams, each host its own master, with
30 % of the packets lost each way (one team). Everything runs inside the namespaces the test makes, and the
test removes them at the end, also when it fails. Where namespaces cannot be made (not
root, no `ip netns`), the test is skipped with the reason.
"""
import glob
import os
import re
import shutil
import signal
import subprocess
import time
from contextlib import contextmanager

import pytest

from bite.runs.bagtrace import merged, read_bag
from rosprocs import wait_until

NET = "10.213.0"
HOSTS = {"a": f"{NET}.1", "b": f"{NET}.2"}
ROBOTS = ["robot1", "robot2", "robot3", "robot4"]
ON_HOST = {"a": ROBOTS[:2], "b": ROBOTS[2:]}
PORT = 11311


def ip(*args, check=True):
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check,
                          timeout=30)


def why_not() -> str:
    """Why namespaces cannot be made here ("" when they can)."""
    if os.geteuid() != 0:
        return "making network namespaces needs root"
    if shutil.which("ip") is None:
        return "no 'ip' command (iproute2)"
    probe = f"bite_probe_{os.getpid()}"
    made = ip("netns", "add", probe, check=False)
    if made.returncode != 0:
        return f"'ip netns add' fails: {made.stderr.strip()}"
    ip("netns", "del", probe, check=False)
    return ""


pytestmark = pytest.mark.skipif(bool(why_not()), reason=why_not() or "namespaces work")


class Hosts:
    """Two namespaces, a veth pair between them, and what runs inside."""

    def __init__(self) -> None:
        tag = os.getpid()
        self.ns = {h: f"bite_{h}_{tag}" for h in HOSTS}
        self.dev = {h: f"bv{h}{tag % 100000}" for h in HOSTS}
        self.procs = []
        self.extra_env = {}       # set for every process started on the hosts
        self.master_of = {h: "a" for h in HOSTS}   # whose master each host's nodes use
        for host in HOSTS:
            ip("netns", "add", self.ns[host])
        ip("link", "add", self.dev["a"], "type", "veth", "peer", "name", self.dev["b"])
        for host, addr in HOSTS.items():
            ip("link", "set", self.dev[host], "netns", self.ns[host])
            ip("-n", self.ns[host], "addr", "add", f"{addr}/24", "dev", self.dev[host])
            ip("-n", self.ns[host], "link", "set", self.dev[host], "up")
            ip("-n", self.ns[host], "link", "set", "lo", "up")

    def env(self, host, home):
        return dict(os.environ, ROS_IP=HOSTS[host], ROS_HOSTNAME=HOSTS[host],
                    ROS_MASTER_URI=f"http://{HOSTS[self.master_of[host]]}:{PORT}",
                    ROS_HOME=str(home),
                    **self.extra_env)

    def run(self, host, args, home, log):
        proc = subprocess.Popen(["ip", "netns", "exec", self.ns[host], *args],
                                env=self.env(host, home), stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append(proc)
        return proc

    def link(self, up):
        ip("-n", self.ns["a"], "link", "set", self.dev["a"], "up" if up else "down")

    def lossy(self, percent):
        """Drop `percent` % of the packets coming into each host over the link (not
        those between a host's own nodes); 100: every one (the devices stay up)."""
        for host, ns in self.ns.items():
            share = "" if percent >= 100 else f"numgen random mod 100 < {percent} "
            for rule in ("add table inet bite",
                         "add chain inet bite in { type filter hook input priority 0; }",
                         f"add rule inet bite in iifname {self.dev[host]} {share}drop"):
                subprocess.run(["ip", "netns", "exec", ns, "nft", *rule.split()],
                               check=True, timeout=30)

    def clear_loss(self):
        """Undo `lossy`: the link carries every packet again."""
        for ns in self.ns.values():
            subprocess.run(["ip", "netns", "exec", ns, "nft", "delete", "table", "inet",
                            "bite"], check=True, timeout=30)

    def stop_all(self):
        for proc in self.procs:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
        for ns in self.ns.values():
            pids = ip("netns", "pids", ns, check=False).stdout.split()
            for pid in pids:
                try:
                    os.kill(int(pid), signal.SIGKILL)
                except ProcessLookupError:
                    pass
        self.procs = []

    def remove(self):
        self.stop_all()
        for ns in self.ns.values():
            ip("netns", "del", ns, check=False)


@contextmanager
def two_hosts():
    hosts = Hosts()
    try:
        yield hosts
    finally:
        hosts.remove()
    assert not any(ns in ip("netns", "list").stdout for ns in hosts.ns.values())


def launch_file(path, host, bag, result, transport="topic", roster=None):
    """The robots of `host` (and, on host a, the mission node recording the run), on the
    team channel `transport`. With a `roster` each host has its own master, and its own
    mission node watching and recording its own robots."""
    parts = ['<launch>', '  <param name="/bite/seed" value="2"/>',
             '  <param name="/bite/wait_for_listeners" value="2"/>']
    extra = [f'    <arg name="roster" value="{roster}"/>'] if roster else []
    for robot in ON_HOST[host]:
        parts += ['  <include file="$(find bite)/launch/robot.launch">',
                  f'    <arg name="robot" value="{robot}"/>',
                  f'    <arg name="team" value="{",".join(ROBOTS)}"/>',
                  '    <arg name="time_scale" value="3"/>',
                  '    <arg name="output" value="log"/>',
                  f'    <arg name="transport" value="{transport}"/>', *extra,
                  '  </include>']
    if roster:
        parts += ['  <node name="mission" pkg="bite" type="bite_mission" output="screen" '
                  f'required="true" args="--team {",".join(ON_HOST[host])} --record {bag} '
                  f'--result {result}"/>']
    elif host == "a":
        parts += ['  <node name="mission" pkg="bite" type="bite_mission" output="screen" '
                  f'required="true" args="--robots 4 --sample --record {bag} '
                  f'--result {result}"/>']
    path.write_text("\n".join(parts + ["</launch>", ""]))
    return path


def roster_file(path):
    """Every robot's datagram address: its host's, a port each."""
    path.write_text("".join(f"{robot}: {HOSTS[host]}:{7411 + ROBOTS.index(robot)}\n"
                            for host, robots in ON_HOST.items() for robot in robots))
    return path


def mission(hosts, tmp_path, name, during=None, transport="topic", masters=1):
    """One run of the sample across the two hosts; `during(text)` acts mid-mission.
    `masters` 2: each host its own master (transport udp, a roster; each host's mission
    node watches and records its own robots, and the run is both bags and outputs).
    Returns (verdict, the recorded run, the mission's output)."""
    home = tmp_path / name
    home.mkdir()
    per_host = masters > 1
    masters_on = list(HOSTS) if per_host else ["a"]
    for host in HOSTS:
        hosts.master_of[host] = host if per_host else "a"
    roster = roster_file(home / "team.roster") if per_host else None
    bags = {h: home / (f"run-{h}.bag" if per_host else "run.bag") for h in masters_on}
    results = {h: home / (f"result-{h}" if per_host else "result") for h in masters_on}
    logs = {h: open(home / f"launch-{h}.log", "w+") for h in HOSTS}
    for host in masters_on:
        hosts.run(host, ["roscore", "-p", str(PORT)], home, logs[host])
        assert wait_until(lambda: subprocess.run(
            ["ip", "netns", "exec", hosts.ns[host], "rostopic", "list"],
            env=hosts.env(host, home), capture_output=True, timeout=30).returncode == 0,
            30), f"the master did not start on host {host}"
    for host in ("b", "a"):
        # roslaunch gives up on the master at its first unanswered question (its check
        # at start, or setting the parameters: 5 s for a new TCP connection whose SYN
        # is sent again after 1 and 3 s), which across a lossy link happens: wait for
        # the master, and launch again until it starts, as an operator would (at 30 %
        # loss each way five tries were not always enough)
        watcher = host if per_host else "a"
        path = launch_file(home / f"{host}.launch", host, bags[watcher], results[watcher],
                           transport, roster)
        hosts.run(host, ["sh", "-c", f"until roslaunch --wait {path}; do "
                         "echo 'roslaunch gave up: launching again'; sleep 1; done"],
                  home, logs[host])

    def text(host="a"):
        logs[host].flush()
        return (home / f"launch-{host}.log").read_text()
    if during is not None:
        during(text)
    assert wait_until(lambda: all(r.exists() for r in results.values()), 240), \
        f"the mission did not end\n{text()}\n--- host b:\n{text('b')[-3000:]}"
    assert wait_until(lambda: all(b.exists() and not b.with_suffix(".bag.active").exists()
                                  for b in bags.values()), 30)
    verdicts = [results[h].read_text() for h in masters_on]
    hosts.stop_all()
    verdict = "OK\n" if all(v.startswith("OK") for v in verdicts) else \
        "".join(v for v in verdicts if not v.startswith("OK"))
    run = merged([read_bag(str(bags[h])) for h in masters_on])
    return verdict, run, "".join(text(h) for h in masters_on)


APART = "finished the plan while this robot was apart"   # bite.engine.transitions (finish_with)


def halts_in_logs(home):
    """Each robot's HALT reason from its own BITE.py log (under ROS_HOME/log), and the
    robots that finished apart from the team (a MERGE saying so). A log line holds one
    engine step (bite.ros.nodes.steplog): `[robot3] STOP a ...; STOP b ...; HALT (plan
    finished)`, so the HALT is any of its parts."""
    halts, apart = {}, set()
    for path in glob.glob(str(home / "log" / "*" / "robot*-bite-*.log")):
        with open(path, errors="replace") as handle:
            for line in handle:
                found = re.search(r"\[(robot\d+)\] (.*)$", line)
                if found is None:
                    continue
                if APART in found.group(2):
                    apart.add(found.group(1))
                for part in found.group(2).split("; "):
                    halt = re.fullmatch(r"HALT\s+\((.*)\)\s*", part)
                    if halt:
                        halts[found.group(1)] = halt.group(1)
    return halts, apart


def finished_as_one_team(out, home):
    """Every robot halted with plan finished, and the robots took the same last decision,
    all of them in it but those that finished apart. From what bite_mission printed, the
    run's observer; not from the bag: across a lossy link `rosbag record`'s own
    connection to a robot drops and is made again, and what was published meanwhile is
    not in the bag. The observer's own connection to a robot across the link can stall
    for tens of seconds too, and a robot's node may end before its last events reach it:
    such a robot's halt is read from its own log, and its last decision is left out of
    the comparison.

    Finished apart: a robot that a stall (20 % loss makes TCP wait out doubled
    retransmission timeouts, tens of seconds now and then) kept out of the team's last
    decisions finds that half the team or more finished the plan while it was out, and
    finishes too, as designed (docs/failures.md, "Healed"): it is left out of the last
    decision. Two halves that each end the plan on their own still fail the test."""
    halts, last, apart = {}, {}, set()
    for line in out.splitlines():
        fields = line.split(None, 3)
        if len(fields) == 4 and fields[1] in ROBOTS and fields[2] in ("halt", "decided"):
            if fields[2] == "halt":
                halts[fields[1]] = fields[3].strip()
            else:
                last[fields[1]] = fields[3].strip()
        if len(fields) == 4 and fields[1] in ROBOTS and APART in fields[3]:
            apart.add(fields[1])
    unseen = [r for r in ROBOTS if r not in halts]
    logged, logged_apart = halts_in_logs(home)
    halts.update({r: logged[r] for r in unseen if r in logged})
    apart |= logged_apart
    assert halts == {r: "plan finished" for r in ROBOTS}, halts
    assert 2 * len(apart) < len(ROBOTS), f"most of the team finished apart: {apart}"
    last = {r: d for r, d in last.items() if r not in unseen and r not in apart}
    # (the outcome, without the team: a teammate silent past the failure timeout at the
    # very last decision is left out of it, with no later decision to readmit it in)
    outcomes = {d.split(" [")[0] for d in last.values()}
    assert len(outcomes) == 1, f"one last decision for all: {last}"
    together = [r for r in ROBOTS if r not in apart]
    assert any(all(r in d.partition(" [")[2] for r in together) for d in last.values()), \
        f"taken by the whole team{' but ' + str(sorted(apart)) if apart else ''}: {last}"


def test_the_sample_across_two_hosts_clean_lossy_and_cut(tmp_path):
    with two_hosts() as hosts:
        verdict, run, out = mission(hosts, tmp_path, "clean")
        assert verdict.startswith("OK"), verdict + out
        assert run.robots() == ROBOTS

        if shutil.which("nft"):
            hosts.lossy(20)
            verdict, run, out = mission(hosts, tmp_path, "lossy")
            # TCP may stall past the failure timeout: a false declaration heals, and the
            # story may then differ from the undisturbed one, but never the end
            finished_as_one_team(out, tmp_path / "lossy")
            hosts.clear_loss()

        def cut(text):
            assert wait_until(lambda: text().count("decided") >= 8, 120), text()
            hosts.link(False)
            time.sleep(5.0)       # the outage itself: the link is down for 5 s
            hosts.link(True)
        verdict, run, out = mission(hosts, tmp_path, "cut", during=cut)
        failures = [e for e in run.events if e.kind == "FAILURE"]
        assert failures, "a 5 s gap is longer than the failure timeout: declared"
        assert [e for e in run.events if e.kind == "READMIT"], "and readmitted"
        finished_as_one_team(out, tmp_path / "cut")
        if not shutil.which("nft"):
            pytest.skip("the 20 % loss run needs nftables (nft), not installed")


def test_the_sample_over_datagrams_with_a_master_per_host_at_30_percent_loss(tmp_path):
    """The datagram team channel, each host its own master and the robots' addresses from
    a roster, the kernel's TCP left as every ROS 1 robot's is (no TCP_RTO_MAX_MS): at 30 %
    of the packets lost each way the four finish as one team."""
    if not shutil.which("nft"):
        pytest.skip("the lossy link needs nftables (nft), not installed")
    with two_hosts() as hosts:
        hosts.extra_env["BITE_TCP_RTO_CAP"] = "off"
        hosts.lossy(30)
        verdict, run, out = mission(hosts, tmp_path, "udp30", transport="udp", masters=2)
        finished_as_one_team(out, tmp_path / "udp30")
        assert run.robots() == ROBOTS
