"""The table of bench/lossy.py in bench/RESULTS.md: what a bad link between two hosts
costs the team, one row per team size and link, written from results.json's "lossy" rows
so that the report always shows the figures last measured and their dates."""
from __future__ import annotations

from typing import Dict, List, Optional


def netns_over_clean(row: Dict[str, object], rows: List[Dict[str, object]]
                     ) -> Optional[float]:
    """A bench/netns_lossy.py row's median time over the clean run's of the same team
    channel, cap and masters (rows written before those fields: topic, on, one)."""
    def shape(r: Dict[str, object]) -> tuple:
        return (r.get("transport", "topic"), r.get("rto_cap", "on"), r.get("masters", 1))
    clean = next((c for c in rows if c.get("loss") == 0 and c.get("time_p50") and
                  shape(c) == shape(row)), None)
    if clean is None or not row.get("time_p50"):
        return None
    return round(float(row["time_p50"]) / float(clean["time_p50"]), 2)  # type: ignore[arg-type]


def _share(value: float) -> str:
    return f"{round(100 * value)} %"


def _times(value: Optional[float]) -> str:
    return "n/a" if value is None else f"{value:.2f}x"


def _figure(value: Optional[float]) -> str:
    return "n/a" if value is None else f"{value:.4g}"


def _link(row: dict) -> str:
    if row["loss"]:
        return f"{round(100 * row['loss'])} % loss"
    if row["silence"]:
        return f"silent one way {row['silence']:g} s"
    return "clean"


def lossy_section(results: dict) -> List[str]:
    """The rows of bench/lossy.py, clean first, then by loss, then by silence."""
    rows = results.get("lossy") or []
    if not rows:
        return []
    ordered = sorted(rows, key=lambda r: (r["robots"], bool(r["silence"]), r["loss"],
                                          r["silence"]))
    lines = ["", "## A bad link between two hosts (bench/lossy.py)", "",
             "The sample mission in the simulation, the team split over two hosts (the "
             "first half and the rest); the link between them lossy under TCP (nothing "
             "lost, stalls behind retransmissions, in order; a lost segment is sent again "
             "0.2 s later for its first seven losses in a row, then after a wait that "
             "doubles, at most 1 s, as "
             "bite.ros.link.sockets sets the team topic's connections on Linux 6.15 and later), "
             "or clean but silent from host "
             "a to host b for a while from a moment drawn per seed in the first minute. "
             "'one team': every robot finished the plan at one barrier; 'apart': every "
             "robot finished it, some because half the team had finished it while they were "
             "apart (as designed), the rest with one last decision; 'two parts': robots "
             "ended the plan by different decisions of their own (at 40 % loss, in the runs "
             "looked at, the same last vote with one robot left out of its team; under a "
             "30 s silence, halves that each ended the plan while one heard nothing of the "
             "other: docs/failures.md, 'On a lossy link'); 'halted': a robot halted "
             "with an error; 'churn': not halted within 3600 virtual seconds. Time to "
             "finish over the same seed's clean run (p50, p95, and the slowest run); "
             "merges, declarations and READYs per decision are medians per run.",
             "", "| robots | link | runs | one team | apart | two parts | halted | churn | "
             "time / clean p50 | p95 | slowest | finish p50 (s) | slowest (s) | merges | "
             "declarations | READYs / decision | measured |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in ordered:
        lines.append(
            f"| {r['robots']} | {_link(r)} | {r['runs']} | {_share(r['one team'])} | "
            f"{_share(r['apart'])} | {_share(r.get('two parts', 0.0))} | "
            f"{_share(r['halted'])} | {_share(r['churn'])} | "
            f"{_times(r['time_over_clean_p50'])} | {_times(r['time_over_clean_p95'])} | "
            f"{_times(r.get('time_over_clean_max'))} | {r['time_p50']:.1f} | "
            f"{_figure(r.get('time_max'))} | {r['merges_p50']:g} | {r['declarations_p50']:g} | "
            f"{r['readys_per_decision_p50']:.2f} | {r['date']} |")
    return lines


def netns_section(results: dict) -> List[str]:
    """The rows of bench/netns_lossy.py: the 4-robot sample on ROS across two network
    namespaces, by team channel, TCP_RTO_MAX_MS cap and packet loss."""
    order = {"topic": 0, "udp": 1}
    rows = sorted(results.get("netns_lossy") or [],
                  key=lambda r: (order.get(r.get("transport", "topic"), 2),
                                 r.get("masters", 1), r.get("rto_cap", "on") != "on",
                                 r["loss"]))
    if not rows:
        return []
    lines = ["", "## A bad link on ROS: two network namespaces (bench/netns_lossy.py)", "",
             "test/ros/test_netns.py's set-up: the master and robots 1-2 on host a, robots "
             "3-4 on host b, the 4-robot sample at time scale 3, `--runs` runs per row; "
             "the loss drops that share of the packets crossing the link on the way into "
             "each host (nftables). 'channel': the team channel (`topic`, the ROS team "
             "topic over TCP; `udp`, datagrams); 'masters': one master on host a for the team, or one per host (`--masters 2`, udp only, the addresses from a roster); 'cap': whether bite set TCP_RTO_MAX_MS "
             "(Linux 6.15+; `off` is what every ROS 1 robot's older kernel gets, "
             "`--rto-cap off`), which matters for every TCP connection left (the master, "
             "services, the recorder) and, over the topic, for the team channel itself. "
             "Outcomes as test_netns judges them, in runs; 'no end': the "
             "mission did not end within test_netns's 240 s (slow or stuck: not told apart). Time from the first to the last recorded event, over the clean run of the same channel and cap; merges, "
             "declarations and READYs per decision from the recorded bag (the recorder's "
             "own connections lose some of them too), medians per run; 'decided two ways': "
             "runs with a barrier whose members took different decisions "
             "(one whose READY a stall kept from the others decided with them, they "
             "without it; it merged back later; bite_mission says FAILED for such a run, "
             "and the team still ends as one).", "",
             "| channel | masters | cap | loss | runs | one team | apart | halted | no end | "
             "decided two ways | time p50 (s) | over clean | merges | declarations | "
             "READYs / decision | measured |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        transport, cap = r.get("transport", "topic"), r.get("rto_cap", "on")
        masters = r.get("masters", 1)
        over = netns_over_clean(r, rows)
        ratio = _times(over) if over is not None else "n/a"
        runs = r["runs"]
        count = lambda share: str(round(share * runs))   # noqa: E731
        lines.append(
            f"| {transport} | {'one' if masters == 1 else 'per host'} | {cap} | {r['loss']} % | {runs} | {r.get('one_team', count(r['one team']))} "
            f"| {count(r['apart'])} | {count(r['halted'])} | {count(r['churn'])} | "
            f"{r['two_ways'] if 'two_ways' in r else 'not counted'} | "
            f"{_figure(r['time_p50'])} | "
            f"{ratio} | {_figure(r['merges_p50'])} | {_figure(r['declarations_p50'])} | "
            f"{_figure(r['readys_per_decision_p50'])} | {r['date']} |")
    return lines


def sim_vs_ros_section(results: dict) -> List[str]:
    """bench/sim_vs_ros.py: each ROS row of netns_lossy beside the simulation's."""
    rows = results.get("sim_vs_ros") or []
    if not rows:
        return []
    lines = ["", "## The simulation beside ROS (bench/sim_vs_ros.py)", "",
             "For every row above, the simulation's 4-robot sample on the same two hosts "
             "(`--seeds` seeds): udp as datagrams each lost with the row's loss; topic as "
             "TCP whose tries are lost with 1 - (1 - p)^2 (a segment and its "
             "acknowledgement), the retransmission timeout capped at 1 s or, cap off, "
             "Linux's 120 s. With one master on host a, host b's robots start late and "
             "so does each behaviour they start, by the calls made to the master across "
             "the link (bite.sim.master: each a TCP connection of its own, resent as "
             "Linux resends; 'calls': host b's roslaunch's, before any of its nodes, a "
             "main node's, a behaviour start's, fitted to the udp rows of one master); "
             "with a master per host none. At test_netns's time scale 3; judged as "
             "bite_mission judges: a robot not started within 30 s never came up, and "
             "the run ends once the others halted ('halted'); a run not ended within "
             "test_netns's 240 s counts as no end, as on ROS. 'one team' as a share of runs; time over the same "
             "seed's clean run, at the median of the runs that ended.", "",
             "| channel | masters | cap | loss | ROS runs | ROS one team | sim one team | "
             "ROS over clean | sim over clean | sim / ROS | calls | measured |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ros, sim = r.get("ros_over_clean"), r.get("sim_over_clean")
        ratio = f"{sim / ros:.2f}" if ros and sim else "n/a"
        lines.append(
            f"| {r['transport']} | {'one' if r['masters'] == 1 else 'per host'} | "
            f"{r['rto_cap']} | {r['loss']} % | {r['ros_runs']} | "
            f"{_share(r['ros_one_team'])} | {_share(r['sim_one_team'])} | "
            f"{_times(ros) if ros else 'n/a'} | {_times(sim) if sim else 'n/a'} | {ratio} | "
            f"{', '.join(map(str, r['master_calls'])) if r.get('master_calls') else '-'} | "
            f"{r['date']} |")
    return lines


def stalls_section(results: dict) -> List[str]:
    """The rows of bench/netns_stalls.py: how late one connection's messages arrive
    across the lossy link, by the sockets' set-up."""
    rows = sorted(results.get("netns_stalls") or [], key=lambda r: r["loss"])
    if not rows:
        return []
    lines = ["", "## A team connection across a lossy link (bench/netns_stalls.py)", "",
             "test_netns's two hosts; one TCP connection per set-up carries 100-byte "
             "messages from host a to host b at 5 a second (a robot's team traffic), all "
             "set-ups at once over the same link; lateness from sending to arriving, of "
             "those that arrived by 20 s after the last was sent (one connection of "
             "`--seconds` per row: a sample, not a distribution's tail). Linux's defaults "
             "are what rospy leaves a connection with; bite.ros.link.sockets gives every TCP "
             "socket of bite's processes linear timeouts (every kernel: 'linear timeouts' "
             "is what a kernel older than 6.15 gets) and a retransmission timeout of at "
             "most 1 s (Linux 6.15 and later).", "",
             "| loss each way | set-up | seconds | arrived | p50 (s) | p90 (s) | p99 (s) | "
             "worst (s) | measured |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['loss']} % | {r['setup']} | {r['seconds']:g} | "
                     f"{_share(r.get('arrived', 0.0))} | {_figure(r.get('p50'))} | "
                     f"{_figure(r.get('p90'))} | {_figure(r.get('p99'))} | "
                     f"{_figure(r.get('max'))} | {r['date']} |")
    return lines
