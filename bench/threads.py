"""CPU per thread of one process, in a decision: where BITE.py's share goes, beside the
floor's peer (bench/PROFILE.md, "per thread").

cpu.py gives each kind of process its CPU per decision; inside a process, py-spy's
samples under two full cores say where threads were, not what they cost. This reads the
kernel's run time of every thread of one process (`/proc/<pid>/task/<tid>/schedstat`,
nanoseconds) every 5 ms while a scenario runs, and names each thread from one
`py-spy dump` (its Python name and where it waits; `pip install py-spy` in the venv,
without it the threads are only numbered). Transient threads (a service call's, a
vote's) are not named and mostly not seen.

    python3 bench/threads.py team 8 robot4    # BITE.py of robot4, toggle plan, 2 pre-started
    python3 bench/threads.py floor 8 robot4   # the whole-architecture floor's peer
    python3 bench/threads.py floor 8 robot4 spin:30   # its peers doing work per message

`team`: windows of 120 ms from each fact made (the marks file), less the same length
0.4 s before it (heartbeats and the rest of an idle team). `floor`: the peer's CPU over
9 s of facts 0.3 s apart, divided by the facts sent in that time (an idle floor costs
nothing). Figures per decision, in ms of one core, largest first.
"""
from __future__ import annotations

import glob
import os
import re
import shutil
import subprocess
import sys
import time
from typing import Dict, List, Optional, Tuple

from cpu import window
from scenarios import exchange_flags

from bite.tools.procs import command_line

HERE = os.path.dirname(os.path.abspath(__file__))
Sample = Tuple[float, Dict[str, float]]
WINDOW = 0.12        # s after a fact made: longer than an 8-robot decision's p95
BASELINE_BEFORE = 0.4
PERIOD = 0.005


def find_process(match: List[str]) -> Optional[int]:
    """The pid whose command line holds every string of `match` as an argument (or as
    the last part of a path)."""
    for entry in os.listdir("/proc"):
        args = command_line(int(entry)) if entry.isdigit() else None
        if args and all(any(a == m or a.endswith("/" + m) for a in args) for m in match):
            return int(entry)
    return None


def thread_names(pid: int) -> Dict[str, str]:
    """tid -> 'python name | innermost frames', from py-spy dump."""
    spy = shutil.which("py-spy") or os.path.join(os.path.dirname(sys.executable), "py-spy")
    dump = subprocess.run([spy, "dump", "--pid", str(pid)], capture_output=True,
                          text=True, check=False).stdout
    names: Dict[str, List[str]] = {}
    current = ""
    for line in dump.splitlines():
        head = re.match(r'Thread (\S+) \((\w+)\): "(.*)"', line)
        if head:
            current = str(int(head.group(1), 0))
            names[current] = [head.group(3)]
        elif current and line.strip() and len(names[current]) < 3:
            names[current].append(line.strip().split(" (")[0])
    return {tid: " | ".join(parts) for tid, parts in names.items()}


def snapshot(pid: int) -> Dict[str, float]:
    """tid -> nanoseconds it has run so far."""
    row: Dict[str, float] = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{tid}/schedstat") as handle:
                row[tid] = int(handle.read().split()[0])
        except OSError:
            pass
    return row


def between(samples: List[Sample], start: float, end: float) -> Optional[Dict[str, float]]:
    """Each thread's run time (ms) between two wall times, from the samples around them
    (cpu.window, which does the same for kinds of process)."""
    got = window(samples, start, end)
    return None if got is None else {tid: ns / 1e6 for tid, ns in got.items()}


def report(per_thread: Dict[str, float], names: Dict[str, str]) -> None:
    print(f"all threads: {sum(per_thread.values()):.2f} ms per decision")
    for tid, ms in sorted(per_thread.items(), key=lambda kv: -kv[1]):
        if abs(ms) >= 0.02:
            print(f"{ms:7.2f}  {tid:>7}  {names.get(tid, '(not named: started later)')}")


def run_team(n: int, robot: str) -> int:
    for old in glob.glob("/tmp/bite-bench-marks-*.txt"):
        os.unlink(old)
    bench = subprocess.Popen([sys.executable, os.path.join(HERE, "bench.py"), "team", str(n),
                              "--prestart", "2", "--transitions", "30", "--observed", "0"],
                             env=dict(os.environ, BENCH_KEEP="1"), stdout=subprocess.DEVNULL)
    pid = None
    while pid is None and bench.poll() is None:
        time.sleep(0.2)
        pid = find_process(["BITE.py", robot])
    if pid is None:
        print("threads.py: BITE.py of", robot, "never started", file=sys.stderr)
        return 1
    time.sleep(5.0 * n)                       # the team started, its connections made
    names = thread_names(pid)
    samples: List[Sample] = []
    while bench.poll() is None and os.path.exists(f"/proc/{pid}"):
        samples.append((time.time(), snapshot(pid)))
        time.sleep(PERIOD)
    bench.wait()
    made: List[float] = []
    for path in glob.glob("/tmp/bite-bench-marks-*.txt"):
        with open(path) as handle:
            made += [float(p[3]) for p in (line.split() for line in handle) if p[2] == "made"]
        os.unlink(path)
    totals: Dict[str, float] = {}
    windows = 0
    for when in made:
        inside = between(samples, when, when + WINDOW)
        idle = between(samples, when - BASELINE_BEFORE - WINDOW, when - BASELINE_BEFORE)
        if inside is None or idle is None:
            continue
        windows += 1
        for tid in set(inside) | set(idle):
            totals[tid] = totals.get(tid, 0.0) + inside.get(tid, 0.0) - idle.get(tid, 0.0)
    if not windows:
        print("threads.py: no decision fell within the samples", file=sys.stderr)
        return 1
    print(f"BITE.py of {robot}, {n} robots: {windows} decisions, each {WINDOW * 1000:.0f} ms "
          f"from the fact made, less as long {BASELINE_BEFORE:g} s before")
    report({tid: ms / windows for tid, ms in totals.items()}, names)
    return 0


def run_floor(n: int, robot: str, work: str = "") -> int:
    """`work`: what each peer also does with each team message (bench.py exchange --work)."""
    bench = subprocess.Popen([sys.executable, os.path.join(HERE, "bench.py"), "exchange",
                              str(n), "--count", "40"] +
                             exchange_flags(True, False, work=work), stdout=subprocess.DEVNULL)
    pid = None
    while pid is None and bench.poll() is None:
        time.sleep(0.1)
        pid = find_process(["exchange.py", "peer", robot])
    if pid is None:
        print("threads.py: the floor's peer", robot, "never started", file=sys.stderr)
        return 1
    time.sleep(6.0)                           # connected, and the facts begun (exchange.py)
    names = thread_names(pid)
    first, began = snapshot(pid), time.time()
    time.sleep(9.0)
    last, ended = snapshot(pid), time.time()
    bench.wait()
    decisions = (ended - began) / 0.3         # exchange.py's pause between facts
    print(f"the floor's peer {robot}, {n} robots: {decisions:.0f} decisions"
          + (f", work {work} per team message" if work else ""))
    report({tid: (ns - first.get(tid, 0)) / 1e6 / decisions for tid, ns in last.items()},
           names)
    return 0


def main() -> int:
    if not (len(sys.argv) == 4 and sys.argv[1] == "team" or
            len(sys.argv) in (4, 5) and sys.argv[1] == "floor"):
        print(__doc__.split("\n\n")[2], file=sys.stderr)
        return 2
    if sys.argv[1] == "team":
        return run_team(int(sys.argv[2]), sys.argv[3])
    return run_floor(int(sys.argv[2]), sys.argv[3], *sys.argv[4:])


if __name__ == "__main__":
    sys.exit(main())
