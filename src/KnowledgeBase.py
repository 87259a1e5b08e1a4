#!/usr/bin/env python3
"""The knowledge base of one robot: KnowledgeBase.py <package> <robot>."""
import sys

from bite.ros.main import run_robot_node


def build(settings, plan):
    from bite.ros.nodes.kb_node import KnowledgeBaseNode
    return KnowledgeBaseNode(settings, plan)


if __name__ == "__main__":
    sys.exit(run_robot_node(sys.argv, "KnowledgeBase.py", "knowledge_base", False, build))
