"""The topics one robot's BITE.py publishes about itself, all through its Writer.

bite/events (every stack event), latched bite/status (its stack and what it waits for),
latched knowledge/stack (the running entries once settled, for a KnowledgeBase.py of its
own: bite/status changes with every READY a barrier collects and would wake it at each
one), latched bite/halted (the reason, for those that only need to know when the robot
is done, as the standard service nodes), bite/counters, and latched bite/masters (how
many masters it registered with: the robot's other processes register again when it goes
up, bite.ros.link.reregister, so that only BITE.py asks the master how it is).
"""
from __future__ import annotations

import functools

from bite.msg import Counters as CountersMsg, Event, Status
from std_msgs.msg import String, UInt32

from bite.ros.names import robot_name
from bite.ros.link.writer import Writer
from bite.ros.nodes.kb_handover import STACK_TOPIC
from bite.ros.link.reregister import MASTERS_TOPIC

HALTED_TOPIC = "bite/halted"   # latched: the reason, once the robot halted


class RobotTopics:
    """The publishers of one robot's own topics."""

    def __init__(self, writer: Writer, robot: str, serve_knowledge: bool) -> None:
        name = functools.partial(robot_name, robot)
        self.events = writer.publisher(name("bite/events"), Event)
        self.status = writer.publisher(name("bite/status"), Status, latch=True)
        self.stack = None if serve_knowledge else writer.publisher(
            name(STACK_TOPIC), Status, latch=True)
        self.halted = writer.publisher(name(HALTED_TOPIC), String, latch=True)
        self.counters = writer.publisher(name("bite/counters"), CountersMsg)
        self.masters = writer.publisher(name(MASTERS_TOPIC), UInt32, latch=True)
