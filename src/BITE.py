#!/usr/bin/env python3
"""BITE's main node for one robot: BITE.py <package> <robot> <member1,...,memberN>."""
import sys

from bite.ros.main import run_robot_node


def build(settings, plan):
    from bite.ros.nodes.bite_node import BiteNode, check_registry
    from bite.ros.settings import plan_paths
    check_registry(plan, settings.package, plan_paths(settings)[0])
    return BiteNode(settings, plan)


if __name__ == "__main__":
    sys.exit(run_robot_node(sys.argv, "BITE.py", "bite", True, build))
