#!/usr/bin/env python3
"""Runs one behaviour process for BITE: BehaviorLauncher.py <robot> <behavior> <params>.

Copy this file and BehaviorBase.py into your package's src/ (chmod +x this one), then list
your behaviours in BEHAVIORS: the behaviorName used in plan.xml -> "module:Class", with the
module found next to this file. BITE.py checks at start (with --list) that every behaviour
of the plan is registered here. The process itself is bite's (`bite.ros.behavior.launch`).
"""
import os
import sys

# Appended, not prepended: a catkin package named like a folder here stays importable.
sys.path.append(os.path.dirname(os.path.realpath(__file__)))

from bite.ros.behavior import launch  # noqa: E402

BEHAVIORS = {
    "Initialize": "sample.initialize:Initialize",
    "MoveToDestination": "sample.move_to_destination:MoveToDestination",
    "Patrol": "sample.patrol:Patrol",
    "SearchEnemy": "sample.search_enemy:SearchEnemy",
    "WaitForInformation": "sample.wait_for_information:WaitForInformation",
    "Attack": "sample.attack:Attack",
    "AttackFromSide": "sample.attack_from_side:AttackFromSide",
}

if __name__ == "__main__":
    sys.exit(launch(BEHAVIORS, sys.argv))
