"""A slower pace for roslaunch's process monitor inside the main node.

`ROSLaunch` (which starts the behaviour processes, as in the original) runs roslaunch's
ProcessMonitor thread, which wakes ten times a second to look for dead children to
respawn and to re-take signal handlers. A BITE node never asks roslaunch to respawn
anything (it restarts crashed behaviours itself, by policy, and finds ended processes
through its own poll), so those wake-ups only cost CPU: measured on this machine they were
a third of an idle robot's main node (2.4 ms of CPU per second, bench idle scenario).

The monitor's loop sleeps through `time.sleep` of its module, so giving that module a
`time` whose `sleep` waits PERIOD instead keeps roslaunch's own code and behaviour, only
slower; the one cost is that stopping the ROSLaunch may take up to PERIOD.
"""
from __future__ import annotations

import time
from types import SimpleNamespace

import roslaunch.pmon

PERIOD = 0.5    # seconds between two rounds of the monitor (roslaunch's own: 0.1)


def _sleep(seconds: float) -> None:
    time.sleep(max(seconds, PERIOD))


def slow_down() -> None:
    """Make this process's roslaunch process monitors wake every PERIOD seconds."""
    if getattr(roslaunch.pmon.time, "sleep", None) is _sleep:
        return
    names = {name: getattr(time, name) for name in dir(time) if not name.startswith("__")}
    roslaunch.pmon.time = SimpleNamespace(**dict(names, sleep=_sleep))
