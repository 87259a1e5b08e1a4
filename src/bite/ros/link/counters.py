"""bite/counters: a node's team-channel traffic by kind, and its drops by cause."""
from __future__ import annotations

import rospy
from bite.msg import Counters as CountersMsg

from bite.team.messages import Counters


def counters_to_ros(robot: str, node: str, counters: Counters) -> CountersMsg:
    sent = sorted(counters.sent.items())
    received = sorted(counters.received.items())
    dropped = sorted(counters.dropped.items())
    return CountersMsg(stamp=rospy.Time.now(), robot=robot, node=node,
                       sent_kinds=[k for k, _ in sent], sent=[v for _, v in sent],
                       received_kinds=[k for k, _ in received],
                       received=[v for _, v in received],
                       dropped_causes=[k for k, _ in dropped],
                       dropped=[v for _, v in dropped])
