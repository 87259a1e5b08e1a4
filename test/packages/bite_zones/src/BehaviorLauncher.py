#!/usr/bin/env python3
"""Runs one behaviour process of bite_zones (copied from bite, BEHAVIORS filled in)."""
import os
import sys

sys.path.append(os.path.dirname(os.path.realpath(__file__)))

from BehaviorBase import launch  # noqa: E402

BEHAVIORS = {
    "Mission": "zones:Mission",
    "Pick": "zones:Pick",
    "Search": "zones:Search",
    "Guard": "zones:Guard",
}

if __name__ == "__main__":
    sys.exit(launch(BEHAVIORS, sys.argv))
