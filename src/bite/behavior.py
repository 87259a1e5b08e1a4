"""The name packages' copies of BehaviorBase.py and BehaviorLauncher.py import.

Copies made for earlier versions of bite say `from bite.behavior import BehaviorBase,
launch`; they keep working. The process itself lives in bite.ros.behavior (it is ROS), and
is imported only when a launcher runs it, so this module keeps the pure core free of rospy.
"""
from __future__ import annotations

from typing import Dict, Sequence

from bite.behaviorbase import BehaviorBase  # noqa: F401  (what older copies import)


def launch(registry: Dict[str, str], argv: Sequence[str]) -> int:
    """BehaviorLauncher.py's work: bite.ros.behavior.launch."""
    from bite.ros.behavior import launch as run_process
    return run_process(registry, argv)
