"""The scenarios: each starts BITE (or the floor) on a private master, runs its probe,
and returns the probe's figures."""
from __future__ import annotations

import os
import time
from typing import List

import memory
from common import (MARKS_VARIABLE, PAUSE_VARIABLE, ROOT, Scenario, common_params,
                    failure_timeout, free_port, robot_includes, tree_rss)


# the exchange floors make bench measures, as (rounds, cheapest), in RESULTS.md's order
# the benchmark behaviours (Writer, Watcher, Toggler) are bite_fixtures' (test/packages)
FIXTURES = '\n    <arg name="package" value="bite_fixtures"/>'

EXCHANGE_VARIANTS = ((False, False), (True, False), (False, True), (True, True))

def exchange_flags(rounds: bool, cheapest: bool, kb_process: bool = False,
                   work: str = "", transport: str = "topic") -> List[str]:
    """The probe-exchange options of one variant."""
    return ["--rounds"] * rounds + ["--cheapest"] * cheapest + \
        ["--kb-process"] * kb_process + (["--work", work] if work else []) + \
        (["--transport", transport] if transport != "topic" else [])

def run_few(n: int, updates: int, pause: float) -> dict:
    """bench/plans/few.xml on n robots on a private master, measured by probe-few."""
    xml = f'''<launch>{common_params(n)}
  <param name="/bite/plan_file" value="{ROOT}/bench/plans/few.xml"/>
  <param name="/bite/dependencies_file" value="{ROOT}/bench/plans/few-dependencies.xml"/>
{robot_includes(n, FIXTURES)}
</launch>'''
    scenario = Scenario(xml, free_port(), {PAUSE_VARIABLE: str(pause),
                                           "BITE_BENCH_UPDATES": str(updates)})
    figures = scenario.probe("probe-few", str(n), str(updates))
    scenario.close()
    figures["date"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    return figures

def run_scale_runs(n: int, scale: float, timeout: float, runs: int) -> dict:
    """The sample on n robots `runs` times over: completed only if every run did (one
    run that passes says little at 32 robots on two cores, where a run that fails is a
    run the team split in); the median wall time, the largest peak."""
    each = [run_scale(n, scale, timeout) for _ in range(runs)]
    walls = sorted(r["wall_s"] for r in each)
    return {"robots": n, "time_scale": scale, "failure_timeout": failure_timeout(n),
            "runs": runs, "completed_runs": sum(r["completed"] for r in each),
            "completed": all(r["completed"] for r in each),
            "verdict": ", ".join(r["verdict"] for r in each),
            "wall_s": walls[len(walls) // 2], "walls_s": [r["wall_s"] for r in each],
            "peak_memory_mib": max(r["peak_memory_mib"] for r in each),
            "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")}

def run_scale(n: int, scale: float, timeout: float) -> dict:
    port = free_port()
    result = f"/tmp/bite-bench-scale-{n}-{port}.txt"
    xml = f'''<launch>{common_params(n)}
  <include file="$(find bite)/launch/sample.launch">
    <arg name="robots" value="{n}"/><arg name="time_scale" value="{scale}"/>
    <arg name="result" value="{result}"/>
  </include>
</launch>'''
    began = time.time()
    scenario = Scenario(xml, port)
    peak = 0
    while scenario.proc.poll() is None and time.time() - began < timeout:
        peak = max(peak, tree_rss(scenario.proc.pid))
        time.sleep(0.5)
    wall = time.time() - began
    scenario.close()
    verdict = open(result).read().split("\n", 1)[0] if os.path.exists(result) else "none"
    return {"robots": n, "time_scale": scale, "completed": verdict == "OK",
            "verdict": verdict, "wall_s": round(wall, 1),
            "peak_memory_mib": round(peak / 2**20, 1),
            "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")}

def original_reference(with_expansion: bool) -> float:
    """The original's fixed waits for one vote transition (from the project book): half a 1 Hz
    monitoring poll on average, per barrier one sleep(1) in its loop plus one sleep(1)
    after it, and one sleep(1) before starting behaviours."""
    barriers = 2 if with_expansion else 1
    return 0.5 + barriers * (1.0 + 1.0) + 1.0

# pre-started launchers per robot in the memory runs: as the latency runs, and none (each
# waiting launcher is a rospy process of its own)
MEMORY_PRESTARTS = (2, 0)

def run_memory(n: int, prestart: int, scale: float, timeout: float) -> dict:
    """The sample on n robots with `prestart` launchers each; PSS sampled every second
    until the mission ends (bench/memory.py)."""
    port = free_port()
    xml = f'''<launch>{common_params(n)}
  <param name="/bite/prestart" value="{prestart}"/>
  <include file="$(find bite)/launch/sample.launch">
    <arg name="robots" value="{n}"/><arg name="time_scale" value="{scale}"/>
  </include>
</launch>'''
    began = time.time()
    scenario = Scenario(xml, port)
    snapshots = list(memory.watch(scenario.proc.pid, lambda: scenario.proc.poll() is None
                                  and time.time() - began < timeout))
    scenario.close()
    figures = memory.summarize(snapshots, n)
    figures.update({"robots": n, "prestart": prestart, "time_scale": scale,
                    "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")})
    return figures

def run_team(n: int, prestart: int, observed: int, transitions: int, pause: float,
             transport: str = "topic") -> dict:
    """The toggle plan on n robots on a private master, measured by probe-team, on the
    team channel `transport`."""
    port = free_port()
    marks = f"/tmp/bite-bench-marks-{port}.txt"
    if os.path.exists(marks):
        os.unlink(marks)
    xml = f'''<launch>{common_params(n)}
  <param name="/bite/prestart" value="{prestart}"/>
  <param name="/bite/plan_file" value="{ROOT}/bench/plans/toggle.xml"/>
  <param name="/bite/dependencies_file" value="{ROOT}/dependencies.xml"/>
  <param name="/bite/wait_for_listeners" value="1"/>
  <param name="/bite/transport" value="{transport}"/>
{robot_includes(n, FIXTURES)}
</launch>'''
    # an environment variable, inherited by every process roslaunch and BITE start: a
    # parameter would cost each new behaviour a call to the master at the measured moment
    scenario = Scenario(xml, port, {MARKS_VARIABLE: marks, PAUSE_VARIABLE: str(pause * n)})
    figures = scenario.probe("probe-team", str(n), str(observed), str(transitions))
    scenario.close()
    if os.path.exists(marks) and not os.environ.get("BENCH_KEEP"):
        os.unlink(marks)
    figures["prestart"] = prestart
    figures["transport"] = transport
    return figures

def run_idle(seconds: float) -> dict:
    """Two robots holding one entry; robot1's nodes measured by probe-idle."""
    idle = Scenario(f'''<launch>
  <param name="/bite/plan_file" value="{ROOT}/test/plans/hold.xml"/>
  <param name="/bite/dependencies_file" value="{ROOT}/dependencies.xml"/>{robot_includes(2)}
</launch>''', free_port())
    figures = idle.probe("probe-idle", str(seconds))
    idle.close()
    figures["date"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    return figures
