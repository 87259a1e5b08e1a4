"""CPU time of a scenario's processes by kind, sampled every few milliseconds.

A decision lasts tens of milliseconds and its work is spread over dozens of processes and
their threads, some of which start or end within it (behaviour processes). Per-process
counters miss both: /proc/<pid>/schedstat counts one thread, /proc/<pid>/stat counts in
10 ms ticks, and a process that ended takes its time with it. So each process of the
scenario (its environment names the scenario's master) is moved into a cpuacct control
group of its kind, whose counter holds every thread of every process that was in it, in
nanoseconds. Processes a member starts begin in their parent's group and are moved to
their own kind's within one scan (20 ms).

Needs root and a writable cgroup hierarchy (cgroup v1 `cpuacct`, or v2); where there is
none, `CpuAccounting.open` returns None with the reason in `unavailable`.
"""
from __future__ import annotations

import bisect
import os
import threading
import urllib.parse
from typing import Callable, Dict, List, Optional, Set, Tuple

from bite.tools.procs import command_line

V1 = "/sys/fs/cgroup/cpuacct"
V2_CANDIDATES = ("/sys/fs/cgroup/unified", "/sys/fs/cgroup")
SCAN_PERIOD = 0.02
unavailable = ""

Classifier = Callable[[List[str]], Optional[str]]


def _port(uri: str) -> Optional[int]:
    try:
        return urllib.parse.urlparse(uri).port
    except ValueError:
        return None


def _v2_root() -> Optional[str]:
    for root in V2_CANDIDATES:
        if os.path.exists(os.path.join(root, "cgroup.controllers")):
            return root
    return None


class CpuAccounting:
    """Control groups named after kinds of process; `read()` gives each kind's CPU
    seconds so far (all threads, processes that ended included)."""

    def __init__(self, root: str, v2: bool, master_uri: str, classify: Classifier) -> None:
        self.root, self.v2, self.master_uri, self.classify = root, v2, master_uri, classify
        self.tag = f"bite-bench-{os.getpid()}"
        self.groups: Dict[str, str] = {}
        self._files: Dict[str, object] = {}
        self._seen: Set[int] = {os.getpid()}   # processes already looked at
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._scan_loop, daemon=True)

    @classmethod
    def open(cls, master_uri: str, classify: Classifier) -> Optional["CpuAccounting"]:
        """Accounting for the processes of the master at `master_uri`, or None."""
        global unavailable
        if os.path.isdir(V1) and os.access(V1, os.W_OK):
            accounting = cls(V1, False, master_uri, classify)
        else:
            root = _v2_root()
            if root is None or not os.access(root, os.W_OK):
                unavailable = "no writable cpuacct or cgroup v2 hierarchy (needs root)"
                return None
            accounting = cls(root, True, master_uri, classify)
        try:
            accounting._scan()
        except OSError as error:
            unavailable = f"cannot make control groups: {error}"
            accounting.close()
            return None
        accounting._thread.start()
        return accounting

    def _group(self, kind: str) -> str:
        path = self.groups.get(kind)
        if path is None:
            path = os.path.join(self.root, f"{self.tag}-{kind.replace(' ', '_')}")
            os.makedirs(path, exist_ok=True)
            self.groups[kind] = path
            name = "cpu.stat" if self.v2 else "cpuacct.usage"
            self._files[kind] = open(os.path.join(path, name))
        return path

    def _ours(self, pid: int) -> Optional[List[str]]:
        """The command line of `pid` if it belongs to this scenario's master."""
        try:
            with open(f"/proc/{pid}/environ", "rb") as handle:
                environ = handle.read().split(b"\0")
        except OSError:
            return None
        argv = command_line(pid)
        if argv is None:
            return None
        uris = [e[len(b"ROS_MASTER_URI="):].decode(errors="replace") for e in environ
                if e.startswith(b"ROS_MASTER_URI=")]
        # roslaunch hands its nodes the URI as it spells it (a host name, a slash)
        return argv if uris and _port(uris[0]) == _port(self.master_uri) else None

    def _scan(self) -> None:
        for name in os.listdir("/proc"):
            if not name.isdigit() or int(name) in self._seen:
                continue
            pid = int(name)
            argv = self._ours(pid)
            kind = self.classify(argv) if argv else None
            self._seen.add(pid)
            if kind is None:
                continue
            with self._lock:
                path = self._group(kind)
            try:
                with open(os.path.join(path, "cgroup.procs"), "w") as procs:
                    procs.write(str(pid))
            except OSError:
                pass                            # it ended meanwhile

    def _scan_loop(self) -> None:
        while not self._stop.wait(SCAN_PERIOD):
            try:
                self._scan()
            except OSError:
                pass

    def read(self) -> Dict[str, float]:
        """Each kind's CPU seconds so far."""
        out: Dict[str, float] = {}
        with self._lock:
            for kind, handle in self._files.items():
                handle.seek(0)
                text = handle.read()
                if self.v2:
                    usec = next(int(line.split()[1]) for line in text.splitlines()
                                if line.startswith("usage_usec"))
                    out[kind] = usec / 1e6
                else:
                    out[kind] = int(text) / 1e9
        return out

    def close(self) -> None:
        """Move what is left back to the root group and remove the groups."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join()
        for kind, path in self.groups.items():
            self._files[kind].close()
            try:
                with open(os.path.join(path, "cgroup.procs")) as procs:
                    pids = procs.read().split()
                for pid in pids:
                    try:
                        with open(os.path.join(self.root, "cgroup.procs"), "w") as root:
                            root.write(pid)
                    except OSError:
                        pass
                os.rmdir(path)
            except OSError:
                pass


def around(times: List[float], start: float, end: float) -> Optional[Tuple[int, int]]:
    """Indexes of the last sample at or before `start` and the first at or after `end`
    in sorted `times`, or None when the samples do not enclose the window."""
    first = bisect.bisect_right(times, start) - 1
    last = bisect.bisect_left(times, end)
    if first < 0 or last >= len(times) or last <= first:
        return None
    return first, last


def window(rows: List[Tuple[float, Dict[str, float]]], start: float, end: float
           ) -> Optional[Dict[str, float]]:
    """CPU seconds by kind between two wall times, from the samples around them."""
    enclosing = around([row[0] for row in rows], start, end)
    if enclosing is None:
        return None
    before, after = rows[enclosing[0]][1], rows[enclosing[1]][1]
    return {kind: after[kind] - before.get(kind, 0.0) for kind in after}


def _median(values: List[float]) -> float:
    ordered = sorted(values)
    return ordered[len(ordered) // 2]


def per_transition(windows: List[Dict[str, float]]) -> Dict[str, object]:
    """CPU milliseconds per transition: the total's median, and each kind's median (a
    few transitions that met a replacement launcher's start-up would dominate a mean)."""
    if not windows:
        return {}
    kinds = sorted({k for w in windows for k in w})
    return {"transitions": len(windows),
            "total_ms_p50": round(1000 * _median([sum(w.values()) for w in windows]), 2),
            "by_kind_ms_p50": {k: round(1000 * _median([w.get(k, 0.0) for w in windows]), 2)
                               for k in kinds}}


INFRASTRUCTURE = ("rosmaster", "rosout", "roslaunch")


def kind_of(argv: List[str]) -> Optional[str]:
    """The kind of a process of a BITE scenario or of the exchange floor (bench/exchange.py
    peer, vote, kb, behavior): the script it runs, behaviour processes as one kind."""
    names = [os.path.basename(a) for a in argv]
    if "exchange.py" in names:
        role = names[names.index("exchange.py") + 1:][:1]
        return f"exchange {role[0]}" if role else None
    for name in names:
        if name.endswith(".py") and name not in ("bench.py",):
            return "behaviour process" if name == "BehaviorLauncher.py" else name
        if name in INFRASTRUCTURE:
            return name
    return None
