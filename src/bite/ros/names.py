"""Where a robot's own ROS names live: in its namespace, or under /bite/<robot>/.

A launch file of this package starts each robot in its own namespace (`<group
ns="robot1">`), and every per-robot name is relative: `bite/events` is
`/robot1/bite/events`. Launch files written for the original BITE start every robot's
nodes in the root namespace (`bite_r0_main_node`, the robot only in `args`); there the
same relative names would be shared by all robots. So in the root namespace a robot's
names live under `/bite/<robot>/`, the original's own convention, and its
behaviour processes are launched in that namespace, where their relative names meet the
knowledge base's. Two robots never share a name, whatever their nodes are called.
"""
from __future__ import annotations

import rospy

ORIGINAL_ROOT = "/bite"


def robot_namespace(robot: str) -> str:
    """The namespace of `robot`'s names, with a trailing slash."""
    namespace = rospy.get_namespace()
    if namespace != "/":
        return namespace
    return f"{ORIGINAL_ROOT}/{robot}/"


def robot_name(robot: str, name: str) -> str:
    """A per-robot name (relative, as `bite/events`) where `robot`'s nodes use it."""
    if rospy.get_namespace() != "/":
        return name
    return robot_namespace(robot) + name


def original_name(robot: str, name: str) -> str:
    """The original BITE's absolute name of a per-robot service (`/bite/r0/vote`)."""
    return f"{ORIGINAL_ROOT}/{robot}/{name}"
