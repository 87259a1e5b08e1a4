"""Processes found by what their command line holds.

roslaunch starts the master, rosout and every node in a process group of its own, so a
test or a benchmark that must end what it started (or measure it) cannot reach them
through the group it made: it finds them by a marker in their arguments instead (the
run's log directory, which each names in its `__log:=` path, or the master's port).
"""
from __future__ import annotations

import os
from typing import List, Optional, Tuple


def command_line(pid: int) -> Optional[List[str]]:
    """The arguments `pid` was started with (None once it has ended)."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as handle:
            raw = handle.read()
    except OSError:
        return None
    return [a.decode(errors="replace") for a in raw.split(b"\0") if a]


def processes_naming(*markers: str) -> List[Tuple[int, str]]:
    """(pid, arguments) of every process but this one whose arguments, joined by spaces
    and ended by one (so that "-p 1131 " does not match port 11311), hold one of
    `markers`."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        argv = command_line(int(entry))
        if argv is None:
            continue                                   # it ended meanwhile
        args = " ".join(argv) + " "
        if any(marker in args for marker in markers):
            found.append((int(entry), args))
    return found
