"""Memory of a robot: proportional set size (PSS) of each of its processes, by kind.

RSS counts every shared page (the interpreter, rospy, libraries) once per process, so a
sum of RSS over a robot's six or more Python processes counts the same pages six times.
PSS divides each shared page among the processes that map it, so PSS sums to what the
team really holds. Read from /proc/<pid>/smaps_rollup (Linux 4.14 and later).

A process belongs to a robot when the robot's name is one of its arguments (BITE.py,
KnowledgeBase.py, StandardMethods.py (or Allocate.py and Vote.py) take it, and so do behaviour processes and
pre-started launchers, BehaviorLauncher.py's first argument); its kind is the script it
runs; BehaviorLauncher.py is a behaviour process BITE spawned for an entry, or a
pre-started launcher (`--standby`), which keeps that command line when it is given an
entry, so that kind counts both the waiting launchers and the behaviours they run.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from typing import Callable, Dict, Iterator, List, Optional, Sequence

from bite.tools.procs import command_line

ROBOT = re.compile(r"^robot\d+$")


@dataclass(frozen=True)
class Sample:
    pid: int
    robot: str
    kind: str
    pss: int           # bytes


def descendants(root: int) -> List[int]:
    """`root` and every process below it."""
    children: Dict[int, List[int]] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as handle:
                # the second field is "(comm)" and may hold spaces: split after it
                ppid = int(handle.read().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(ppid, []).append(int(entry))
    found, stack = [], [root]
    while stack:
        pid = stack.pop()
        found.append(pid)
        stack.extend(children.get(pid, []))
    return found


def pss_of(pid: int) -> Optional[int]:
    try:
        with open(f"/proc/{pid}/smaps_rollup") as handle:
            for line in handle:
                if line.startswith("Pss:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        return None
    return None


def classify(argv: Sequence[str]) -> Optional[Sample]:
    """(robot, kind) of a BITE process from its command line; None for others."""
    scripts = [os.path.basename(a) for a in argv if a.endswith(".py")]
    robots = [a for a in argv if ROBOT.match(a)]
    if not scripts or not robots:
        return None
    kind = scripts[0]
    if kind == "BehaviorLauncher.py":
        kind = "pre-started launcher (waiting or running)" if "--standby" in argv \
            else "behaviour process (spawned)"
    return Sample(0, robots[0], kind, 0)


def snapshot(root: int) -> List[Sample]:
    """Every BITE process under `root` with its PSS now."""
    out = []
    for pid in descendants(root):
        argv = command_line(pid)
        if argv is None:
            continue
        found = classify(argv)
        pss = pss_of(pid)
        if found is not None and pss is not None:
            out.append(Sample(pid, found.robot, found.kind, pss))
    return out


def per_robot(samples: Sequence[Sample]) -> Dict[str, int]:
    totals: Dict[str, int] = {}
    for s in samples:
        totals[s.robot] = totals.get(s.robot, 0) + s.pss
    return totals


def watch(root: int, running: Callable[[], bool], period: float = 1.0) -> Iterator[List[Sample]]:
    """Snapshots every `period` seconds while `running()`."""
    while running():
        yield snapshot(root)
        time.sleep(period)


def summarize(snapshots: Sequence[List[Sample]], robots: int) -> dict:
    """The moment the robots held most (the largest mean PSS per robot), in MiB: the
    mean and largest robot then, and per kind of process how many a robot had and
    what one held on average."""
    full = [s for s in snapshots if len(per_robot(s)) == robots]
    if not full:
        return {"error": "no moment with every robot's processes"}
    peak = max(full, key=lambda s: sum(per_robot(s).values()))
    totals = per_robot(peak)
    kinds: Dict[str, List[int]] = {}
    for s in peak:
        kinds.setdefault(s.kind, []).append(s.pss)
    mib = 2 ** 20
    return {"per_robot_mib": {"mean": round(sum(totals.values()) / robots / mib, 1),
                              "max": round(max(totals.values()) / mib, 1)},
            "by_kind": {kind: {"per_robot": round(len(v) / robots, 2),
                               "each_mib": round(sum(v) / len(v) / mib, 1)}
                        for kind, v in sorted(kinds.items())},
            "snapshots": len(snapshots)}


FLOOR_CODE = ("import bite.ros, rospy\n"
              "print(next(int(l.split()[1]) for l in open('/proc/self/smaps_rollup')"
              " if l.startswith('Pss:')) * 1024)")


def rospy_floor() -> Optional[int]:
    """PSS of a process that only imports rospy (as BITE's processes do, without numpy),
    alone: what every rospy process of a robot costs before it does anything (alone,
    its shared pages count whole; in a team they are divided, so this is an upper
    bound of that floor)."""
    done = subprocess.run([sys.executable, "-c", FLOOR_CODE], capture_output=True,
                          text=True, timeout=60)
    try:
        return int(done.stdout.strip().splitlines()[-1])
    except (IndexError, ValueError):
        return None

