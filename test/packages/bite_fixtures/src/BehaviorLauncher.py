#!/usr/bin/env python3
"""Runs one behaviour process for bite's tests and benchmarks: the test-only behaviours
beside this file, and the sample's Patrol from bite's own src/ (this package sits in
bite's test/packages), where BehaviorBase.py is too."""
import os
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.append(HERE)
sys.path.append(os.path.join(HERE, "..", "..", "..", "..", "src"))   # bite's src/

from bite.ros.behavior import launch  # noqa: E402

BEHAVIORS = {
    "Patrol": "sample.patrol:Patrol",   # the sample's, which the benchmark plans run
    # the failure tests': a behaviour that crashes, one that ignores stop messages
    "Crash": "faulty:Crash",
    "Stubborn": "faulty:Stubborn",
    "Finish": "faulty:Finish",
    # the benchmarks'
    "Toggler": "bench_behaviors:Toggler",
    "Writer": "bench_behaviors:Writer",
    "Watcher": "bench_behaviors:Watcher",
}

if __name__ == "__main__":
    sys.exit(launch(BEHAVIORS, sys.argv))
