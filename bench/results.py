"""bench/results.json and bench/RESULTS.md: loading, saving, and the report written from
the figures, with each goal of the performance issue, met or not."""
from __future__ import annotations

import json
import os
from typing import List, Tuple

from common import HERE
from scenarios import EXCHANGE_VARIANTS
from probes import FEW_KEY
from lossy_table import lossy_section, netns_section, sim_vs_ros_section, stalls_section
from explore_table import explore_section


RESULTS_JSON = os.path.join(HERE, "results.json")

RESULTS_MD = os.path.join(HERE, "RESULTS.md")

def load_results() -> dict:
    with open(RESULTS_JSON) as handle:
        return json.load(handle)

def save_results(results: dict) -> None:
    """results.json, and RESULTS.md rendered from it."""
    with open(RESULTS_JSON, "w") as handle:
        json.dump(results, handle, indent=2)
    with open(RESULTS_MD, "w") as handle:
        handle.write(render(results))
    print("wrote bench/results.json and bench/RESULTS.md")

def replace_rows(rows: List[dict], new: dict, keys: Tuple[str, ...]) -> None:
    """Put `new` into `rows` in place of the row that matches it on `keys`."""
    for index, row in enumerate(rows):
        if all(row.get(k) == new.get(k) for k in keys):
            rows[index] = new
            return
    rows.append(new)

def save_rows(section: str, rows: List[dict], keys: Tuple[str, ...]) -> None:
    """Put `rows` into results.json's `section`, each in place of the row that matches it
    on `keys` (the others measured before stay), and write both files again."""
    results = load_results()
    kept = results.setdefault(section, [])
    for row in rows:
        replace_rows(kept, row, keys)
    save_results(results)

def robots_cell(team_row: dict) -> str:
    """A team row's size, with its team channel where it is not the topic."""
    transport = team_row.get("transport", "topic")
    return f"{team_row['robots']}" + ("" if transport == "topic" else f" ({transport})")

def scale_runs(row: dict) -> Tuple[int, int]:
    """(runs completed, runs) of a scale row; rows from before --runs were one run."""
    return row.get("completed_runs", int(row["completed"])), row.get("runs", 1)

def exchange_figure(results: dict, n: int, rounds: bool, cheapest: bool,
                    figure: str, transport: str = "topic") -> dict:
    """One figure of one exchange floor variant ({} if it was not measured)."""
    return next((e.get(figure) or {} for e in results.get("exchange", [])
                 if e.get("robots") == n and bool(e.get("rounds")) == rounds and
                 bool(e.get("cheapest")) == cheapest and
                 e.get("transport", "topic") == transport), {})

def exchange_latency(results: dict, n: int, rounds: bool, cheapest: bool,
                     transport: str = "topic") -> dict:
    """The latency summary of one exchange floor variant ({} if it was not measured)."""
    return exchange_figure(results, n, rounds, cheapest, "latency_ms", transport)

def render(results: dict) -> str:
    """RESULTS.md from results.json."""
    def fmt(s: dict) -> str:
        if not s or s.get("p50") is None:
            return "n/a"
        return f"p50 {s['p50']} ms, p95 {s['p95']} ms (n={s['n']})"
    m = results["machine"]
    lines = ["# Benchmark results", "",
             f"Written by `make bench` on {results['date']}; machine `{m['host']}`, "
             f"{m['cpus']} CPUs, Python {m['python']}, kernel {m['kernel']}. "
             "Every figure comes from bench/results.json: of that run, but for the parts "
             "measured again alone since (`bench.py decisions`, `memory`, `few`), which "
             "carry the date they were measured.", "",
             "## Floor", "",
             f"One hop of a small message between two processes on one master: "
             f"{fmt(results['floor'].get('one_hop_ms', {}))}.", "",
             "## Floor of a decision: its message exchange alone (bench/exchange.py)", "",
             "n processes on one master do only what a decision needs: the fact reaches "
             "each, each sends its READY to all the others on one topic (the team topic's "
             "message type and publisher settings), and each, holding all READYs, calls "
             "its own vote service. No engine, knowledge base, behaviours, events or "
             "logs. From the fact sent to the last vote answered.", "",
             "'Whole architecture' adds, for each robot, the other processes the "
             "architecture requires (a knowledge base, two behaviour processes) and the "
             "least each must hear in a decision: the fact passed to the knowledge base "
             "and a stop to the running behaviour; after the vote, the DECISION event "
             "(read by the probe), an assignment to the next behaviour process, which "
             "attaches to the knowledge base (the Attach service), and the new stack to "
             "the knowledge base. Still no engine, no logs, no work of its own in any "
             "process: what the architecture costs with rospy on this machine.", "",
             "A robot's own topics are written without a queue, as bite.ros.link.writer does; "
             "the team topic has rospy's queued publisher, as bite.ros.link.channel.", "",
             "'Cheapest' is the lowest any implementation of the architecture could reach "
             "with rospy here: the cheapest barrier there is instead of all to all (every "
             "robot sends its READY to robot1 on a topic of robot1's own, and robot1, "
             "holding them all, sends one COMMIT on the team topic, after which every "
             "robot votes: about 2(n-1) receptions instead of n(n-1)), and every message "
             "written without a queue. BITE does neither (its READYs go on the one team "
             "topic, which a recording holds whole, and no stalled teammate can block "
             "its team messages).", "",
             "| robots | exchange alone | in one-hop floors (p50) | whole architecture "
             "| in one-hop floors (p50) | cheapest: exchange alone | cheapest: "
             "whole architecture |", "|---|---|---|---|---|---|---|"]
    one_hop = (results["floor"].get("one_hop_ms") or {}).get("p50")
    for n in sorted({e.get("robots") for e in results.get("exchange", [])}):
        cells = []
        for rounds, cheapest in EXCHANGE_VARIANTS:
            lat = exchange_latency(results, n, rounds, cheapest)
            cells.append(fmt(lat) if lat else "n/a")
            if not cheapest:
                cells.append(str(round(lat["p50"] / one_hop, 1)
                                 if one_hop and lat.get("p50") else "n/a"))
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    udp = [e for e in results.get("exchange", []) if e.get("transport") == "udp"]
    if udp:
        lines += ["", "The whole architecture with the team's messages as datagrams "
                  "(`bench.py decisions --transport udp`): each peer's UDP socket read by "
                  "its own main loop, each message sent to each other peer in BITE's "
                  "frame; the rest as above. Measured in the same run as the topic's "
                  "floor of its size and the team over datagrams.", "",
                  "| robots | whole architecture over datagrams | CPU / decision (p50) | "
                  "the topic's, same run |", "|---|---|---|---|"]
        for e in sorted(udp, key=lambda e: e["robots"]):
            topic = exchange_latency(results, e["robots"], True, False).get("p50")
            lines.append(f"| {e['robots']} | {fmt(e.get('latency_ms') or {})} | "
                         f"{(e.get('cpu_per_decision') or {}).get('total_ms_p50')} ms | "
                         f"p50 {topic} ms |")
    lines += ["", "## Team transitions (bench/plans/toggle.xml)", "",
              "Measured with nobody else on the team topic. The probe reads the team "
              "topic (message counts, READY send stamps) only during the observed "
              "transitions before them, because a reader there (a recorder, too) slows "
              "every decision: those transitions' latency is the column 'observed'.", "",
              "| robots | pre-started launchers | transitions | decision latency | in floors "
              "(p50) | observed: decision latency | start latency (a robot's decision to "
              "its process in run(), slowest robot) | barrier msgs / transition | FACT msgs "
              "/ update | recipients / FACT | measured |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for t in results["team"]:
        if "error" in t:
            lines.append(f"| ? | | error: {t['error'][:80]} | | | | | | | | |")
            continue
        lines.append(f"| {robots_cell(t)} | {t.get('prestart', 0)} | {t['transitions']} | "
                     f"{fmt(t['decision_latency_ms'])}"
                     f" | {t.get('decision_latency_p50_in_floors', 'n/a')} | "
                     f"{fmt((t.get('observed') or {}).get('decision_latency_ms', {}))} | "
                     f"{fmt(t['start_latency_ms'])} | {t['barrier_messages_per_transition']} | "
                     f"{t['fact_messages_per_update']} | {t['recipients_per_fact']} | "
                     f"{t.get('date', results['date'])} |")
    lines += ["", "Where the decision latency goes, in the observed transitions (p50, ms; "
              "send stamps on one clock): the "
              "fact made -> its FACT on the team topic -> the last robot's READY sent -> "
              "the last robot's DECISION; and from the fact made to the last DECISION, the "
              "share of the cores busy (/proc/stat, 10 ms ticks) and of the time some "
              "runnable task waited for a core (CPU pressure), sampled every 5 ms.", "",
              "| robots | pre-started | made -> FACT | FACT -> last READY | last READY -> "
              "last DECISION | cores busy | some task waited for a core |",
              "|---|---|---|---|---|---|---|"]
    for t in results["team"]:
        watched = t.get("observed") or {}
        parts = watched.get("decision_breakdown_ms")
        busy = (watched.get("cores_busy_during_decision_percent") or {}).get("p50")
        waited = (watched.get("cpu_waited_during_decision_percent") or {}).get("p50")
        if parts:
            lines.append(f"| {robots_cell(t)} | {t.get('prestart', 0)} | " + " | ".join(
                str(parts[k].get("p50")) for k in ("made_to_fact_on_team_topic",
                                                   "fact_to_last_ready_sent",
                                                   "last_ready_to_last_decision")) +
                         f" | {busy} % | {waited} %"
                         " |")
    lines += cpu_section(results) + few_section(results) + lossy_section(results) + \
        netns_section(results) + sim_vs_ros_section(results) + stalls_section(results) + \
        explore_section(results)
    idle = results["idle"]
    lines += ["", "## Idle CPU", "",
              f"One robot monitoring a plan with no changes for {idle.get('seconds')} s: "
              f"{idle.get('total_percent')} % of one core in total; per node "
              f"{idle.get('cpu_percent_of_a_core')}. Measured "
              f"{idle.get('date', results['date'])}.", "",
              "## Scale: the sample mission", "",
              "Each team size is run several times (`--runs`); it completed if every run "
              "did. Wall time: the median run's.", "",
              "| robots | time scale | failure timeout | runs completed (verdicts) | wall time "
              "| peak memory (RSS summed over all processes: shared pages counted once per "
              "process) | measured |",
              "|---|---|---|---|---|---|---|"]
    for s in results["scale"]:
        done, runs = scale_runs(s)
        walls = ", ".join(f"{w} s" for w in s.get("walls_s", [s["wall_s"]]))
        lines.append(f"| {s['robots']} | {s['time_scale']} | "
                     f"{s.get('failure_timeout', '')} s | {done} of {runs} ({s['verdict']}) | "
                     f"{s['wall_s']} s ({walls}) | {s['peak_memory_mib']} MiB | "
                     f"{s.get('date', results['date'])} |")
    if results.get("memory"):
        lines += ["", "## Memory per robot (bench/memory.py)", "",
                  "Proportional set size (PSS: each shared page divided among the processes "
                  "that map it) of every process of a robot, at the moment of the sample "
                  "mission when the robots held most; per kind of process, how many a robot "
                  "had then and what one held on average.", "",
                  "| robots | pre-started launchers | measured | PSS per robot (mean, "
                  "largest) | by kind: per robot × MiB each |", "|---|---|---|---|---|"]
        for m in results["memory"]:
            per = m.get("per_robot_mib") or {}
            kinds = "; ".join(f"{k} {v['per_robot']} × {v['each_mib']}"
                              for k, v in (m.get("by_kind") or {}).items())
            lines.append(f"| {m['robots']} | {m['prestart']} | {m.get('date', '')} | "
                         f"{per.get('mean')} MiB, {per.get('max')} MiB | "
                         f"{kinds or m.get('error', '')} |")
        floor = results.get("memory_rospy_floor_mib")
        if floor:
            lines += ["", f"A process that only imports rospy (after bite.ros, as BITE's "
                      f"processes do) holds {floor} MiB alone (bench/memory.py, rospy_floor; "
                      "alone, its shared pages count whole). A robot of the sample "
                      "(robot.launch) runs BITE.py, which serves the standard methods and "
                      "keeps the knowledge base in its process, and one behaviour process "
                      "per entry of its stack: three at the sample's deepest (initialize > "
                      "patrol > wait_for_information), and for a moment more while a "
                      "transition's stopped processes end and the next ones start; each "
                      "pre-started launcher is one more such process. A launch file "
                      "that starts KnowledgeBase.py (the original's, or robot.launch with "
                      "knowledge:=false) adds one more such process per robot. What each "
                      "process no longer imports is in bench/PROFILE.md (Memory)."]
    ref = results["original_reference_s"]
    lines += ["", "## The original's design, for reference", "",
              f"Fixed waits of the original per vote transition (its sleeps, from the project book): "
              f"{ref['vote_then_leaf']} s when the new node is a leaf, "
              f"{ref['vote_then_expansion']} s when it expands; its measured median was "
              f"{ref['measured_by_ROS-ON-DEBIAN_median']} s.", ""]
    measured = goals(results)
    lines += ["## Goals (issue #21), as measured in this run", ""] + \
        [f"- {text}" for text in measured] + [""]
    if any(text.endswith("NOT met") for text in measured):
        lines += ["Why a goal is not met, measured: bench/PROFILE.md, 'Why the goals are not "
                  "met'.", ""]
    return "\n".join(lines)

def exchange_cpu(results: dict, n: int) -> dict:
    """The whole-architecture floor's CPU per decision at n robots ({} if not measured)."""
    return exchange_figure(results, n, True, False, "cpu_per_decision")

def cpu_section(results: dict) -> List[str]:
    """The CPU a decision costs the team, beside the whole-architecture floor's."""
    rows = [t for t in results["team"] if (t.get("cpu_per_decision") or {}).get("by_kind_ms_p50")]
    if not rows:
        return []
    lines = ["", "## CPU per decision (bench/cpu.py)", "",
             "CPU time of every process of the scenario (all threads; processes that "
             "start or end within the window included: each kind of process is a cpuacct "
             "control group) from the fact made to the last robot's DECISION, and for the "
             "whole-architecture floor from the fact sent to the last vote answered; the "
             "probe itself is not counted. Medians over the measured decisions, in ms of one "
             "core (the kinds' medians need not add up to the total's). bench/PROFILE.md "
             "says where it goes inside the nodes.", "",
             "| robots | pre-started | measured | floor: CPU / decision (p50) | BITE: CPU / "
             "decision (p50) | ratio | BITE by kind of process (p50, all robots of a kind) |",
             "|---|---|---|---|---|---|---|"]
    for t in rows:
        mine = t["cpu_per_decision"]
        floor = exchange_cpu(results, t["robots"]).get("total_ms_p50")
        ratio = round(mine["total_ms_p50"] / floor, 2) if floor else "n/a"
        kinds = "; ".join(f"{k} {v}" for k, v in sorted(
            mine["by_kind_ms_p50"].items(), key=lambda kv: -kv[1]) if v >= 0.1)
        lines.append(f"| {robots_cell(t)} | {t.get('prestart', 0)} | {t.get('date', '')} | "
                     f"{floor} ms | {mine['total_ms_p50']} ms | {ratio} | {kinds} |")
    return lines

def few_section(results: dict) -> List[str]:
    """The scenario where a key matters to few robots (bench/plans/few.xml)."""
    few = results.get("few") or {}
    if not few.get("updates"):
        return []
    return ["", "## A key few robots need (bench/plans/few.xml)", "",
            f"{few['robots']} robots; robot1 writes `{FEW_KEY}` {few['updates']} times; only "
            f"the Watcher behaviour depends on it (bench/plans/few-dependencies.xml), which "
            f"the allocation gives to {', '.join(few['interested_robots'])}; no condition "
            "names it. Read from the team topic: FACT messages carrying each update and "
            "their recipients; the interested robots of each update are computed by the "
            "probe from the plan's dependencies and each robot's running entries "
            f"(bite/status) when it was sent. Measured {few.get('date', '')}.", "",
            "| FACT messages / update | recipients / update | interested / update | "
            "updates sent to others than the interested |", "|---|---|---|---|",
            f"| {few['fact_messages_per_update']} | {few['recipients_per_update']} | "
            f"{few['interested_per_update']} | "
            f"{few['updates_sent_to_others_than_the_interested']} |"]

def goals(results: dict) -> List[str]:
    """Each goal of the benchmark issue against this run's figures: met or not."""
    def verdict(ok: bool) -> str:
        return "met" if ok else "NOT met"
    out = []
    for t in results["team"]:
        p50 = (t.get("decision_latency_ms") or {}).get("p50")
        floor = exchange_latency(results, t.get("robots"), True, False).get("p50")
        if t.get("prestart") and p50 is not None and floor:
            bound = 1.5 if t["robots"] >= 8 else 1.3
            udp = exchange_latency(results, t["robots"], True, False, "udp").get("p50") \
                if t.get("transport") == "udp" else None
            beside = f" (the floor over datagrams: {udp} ms)" if udp else ""
            out.append(f"Decision latency p50 within {bound}x the whole-architecture floor, "
                       f"{robots_cell(t)} robots (pre-started {t['prestart']}): {p50} ms = "
                       f"{round(p50 / floor, 2)}x the floor's {floor} ms{beside}, "
                       f"{verdict(p50 <= bound * floor)}")
    for t in results["team"]:
        mine = (t.get("cpu_per_decision") or {}).get("total_ms_p50")
        floor = exchange_cpu(results, t.get("robots")).get("total_ms_p50")
        if t.get("prestart") and mine is not None and floor:
            out.append(f"CPU per decision within 1.5x the whole-architecture floor's, "
                       f"{robots_cell(t)} robots: {mine} ms = {round(mine / floor, 2)}x the "
                       f"floor's {floor} ms, {verdict(mine <= 1.5 * floor)}")
    for t in results["team"]:
        p50 = (t.get("start_latency_ms") or {}).get("p50")
        if t.get("prestart") and p50 is not None:
            out.append(f"Start latency p50 within 50 ms with pre-started launchers, "
                       f"{robots_cell(t)} robots: {p50} ms, {verdict(p50 <= 50)}")
    few = results.get("few") or {}
    if few.get("updates"):
        ok = few["fact_messages_per_update"] == 1 and \
            few["updates_sent_to_others_than_the_interested"] == 0
        out.append(f"A key {few['interested_per_update']} of {few['robots']} robots need: "
                   f"{few['fact_messages_per_update']} FACT message per update, "
                   f"{few['recipients_per_update']} recipients per update, updates whose "
                   f"recipients were not exactly the interested robots: "
                   f"{few['updates_sent_to_others_than_the_interested']} of "
                   f"{few['updates']}: {verdict(ok)}")
    idle = results["idle"].get("total_percent")
    if idle is not None:
        out.append(f"Idle CPU under 1 % of a core per robot: {idle} %, {verdict(idle < 1)}")
    for m in results.get("memory", []):
        mean = (m.get("per_robot_mib") or {}).get("mean")
        if mean is not None:
            out.append(f"Memory: PSS per robot within 120 MiB at {m['robots']} robots "
                       f"({m['prestart']} pre-started launchers each): {mean} MiB, "
                       f"{verdict(mean <= 120)}")
    big = [s for s in results["scale"] if s["robots"] == 32]
    if big:
        done, runs = scale_runs(big[0])
        out.append(f"32 robots complete the sample mission: {done} of {runs} runs "
                   f"({big[0]['verdict']}; median {big[0]['wall_s']} s), "
                   f"{verdict(big[0]['completed'])}")
    return out
