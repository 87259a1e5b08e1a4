"""Behaviours of the benchmark plan (bench/plans/toggle.xml).

They do as little as possible, so that what the benchmark measures is the engine: one
robot writes the facts, and the marks the harness needs go to a file (one appended line
each), not to a ROS topic whose set-up would load the master at the measured moment.
"""
import os
import time

from bite.behaviorbase import BehaviorBase


def mark(text: str) -> None:
    """Append 'robot node kind wall-time' to the file named by $BITE_BENCH_MARKS. Like
    $BITE_BENCH_PAUSE, bench.py sets it for the whole launch: reading a parameter would
    ask the master, at the very moment the benchmark measures."""
    path = os.environ.get("BITE_BENCH_MARKS", "")
    if path:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, (text + "\n").encode())   # one write: lines never interleave
        finally:
            os.close(fd)


class Toggler(BehaviorBase):
    """At a: the first robot clears B halfway through a pause, then sets A. At b: the
    mirror. The clearing is a fact update of its own, sent to the whole team: made at
    once, it would land while teammates are still deciding the transition that started
    this entry, and the decision measured would not be the engine's alone."""

    def run(self):
        mine, other = ("A", "B") if self.node == "a" else ("B", "A")
        mark(f"{self.robotName} {self.node} run {time.time():.6f}")
        if self.robotName != sorted(self.team)[0]:
            return
        half = float(os.environ.get("BITE_BENCH_PAUSE", "") or 0.5) / 2
        if not self.sleep(half):
            return
        self.update(other, "False")
        if self.sleep(half):
            made = time.time()
            self.update(mine, "True")
            mark(f"{self.robotName} {self.node} made {made:.6f}")


class Writer(BehaviorBase):
    """bench/plans/few.xml: writes `Sighting` $BITE_BENCH_UPDATES times (default 20), one
    every $BITE_BENCH_PAUSE seconds, after waiting 4 pauses for the teammates' entries to
    settle. Only Watcher depends on the key, and no condition names it, so each update
    should reach only the robots that run Watcher."""

    def run(self):
        pause = float(os.environ.get("BITE_BENCH_PAUSE", "") or 0.5)
        count = int(os.environ.get("BITE_BENCH_UPDATES", "") or 20)
        if not self.sleep(4 * pause):
            return
        for index in range(count):
            self.update("Sighting", str(index))
            mark(f"{self.robotName} {self.node} made {time.time():.6f}")
            if not self.sleep(pause):
                return


class Watcher(BehaviorBase):
    """bench/plans/few.xml: depends on `Sighting` and only listens."""
