"""The ROS nodes of a robot and of the tools: BITE.py (`bite_node`, with its method calls,
step log, own topics and relay to the knowledge base), KnowledgeBase.py (`kb_node`), the
standard method services (`services_node`), `bite_mission` and `bite_monitor`."""
