"""A ROS master started again on the same URI: tell it again what this process has.

rospy tells the master about a node once, in init_node, and about each topic and service
once, when it is made. A master that is restarted (roscore ended, the master's machine
rebooted) answers on the same URI but knows nothing of them, so no new connection to this
node could be made: no new behaviour would hear its control topic, find the knowledge
base's services or reach an allocation service. Connections made before keep working.
`register_again` walks rospy's own tables of publications, subscriptions and services and
registers each again; for each subscription the master's list of publishers is handed to
this node's slave API (publisherUpdate), which connects to any it lacks.

Who notices a new master: a robot's main node asks the master once a second
(bite.ros.link.master_watch), and when it has registered with a new one it counts it on its
latched `bite/masters` topic, whose connections outlive the master. The robot's other
processes (its knowledge base, each behaviour process and pre-started launcher) follow
that count (`follow_main_node`) instead of asking the master each: a question a second
from every process of every robot was most of what a master of 32 robots was asked
while idle, and, at their start, enough to make it miss roslaunch's own 5-second
question (bench/PROFILE.md). Processes that run without a robot's main node (the standard
methods' services of launch files written for the original, bite_mission) ask the
master themselves (`keep_registered`).
"""
from __future__ import annotations

import threading
import time
import xmlrpc.client
from typing import Any, Callable, Dict, List, Optional

import rospy
from rospy.impl.registration import get_service_manager, get_topic_manager
from std_msgs.msg import UInt32

from bite.ros.link.master_watch import PERIOD, knows_node, master_proxy
from bite.ros.names import robot_name

MASTERS_TOPIC = "bite/masters"   # latched UInt32: the masters the main node registered with
FIRST_MASTER = 1        # the count the main node starts with
FOLLOW_PATIENCE = 60.0   # seconds a follower tries to register with a new master


def register_again(params: Optional[Dict[str, Any]] = None) -> int:
    """Register every publication, subscription and service of this process with the
    master that answers now (and set `params`, a name -> value dict, first, for the
    processes that will start and read them). Returns how many were registered."""
    caller_id = rospy.get_name()
    uri = rospy.get_node_uri()
    master = master_proxy()
    for name, value in (params or {}).items():
        master.setParam(caller_id, name, value)
    topics, services = get_topic_manager(), get_service_manager()
    count = 0
    for name, data_type in topics.get_publications():
        master.registerPublisher(caller_id, name, data_type, uri)
        count += 1
    for name, data_type in topics.get_subscriptions():
        code, _message, publishers = master.registerSubscriber(caller_id, name, data_type,
                                                               uri)
        if code == 1 and publishers:
            xmlrpc.client.ServerProxy(uri).publisherUpdate("/master", name, publishers)
        count += 1
    for name, service_uri in services.get_services():
        master.registerService(caller_id, name, service_uri, uri)
        count += 1
    return count


def keep_registered(on_again: Callable[[int], None] = lambda count: None) -> threading.Event:
    """Watch, once a second, for a master that does not know this node, and register
    again then (`on_again` gets the count). Setting the returned event ends the watch."""
    stop = threading.Event()

    def loop() -> None:
        while not stop.wait(PERIOD) and not rospy.is_shutdown():
            _register_if_unknown(on_again)      # not now: next time
    threading.Thread(target=loop, name="keep-registered", daemon=True).start()
    return stop


def _register_if_unknown(on_again: Callable[[int], None]) -> bool:
    """Register again if the master that answers does not know this node (`on_again`
    gets the count). True once this node is known: it was, or it registered now; False
    when no master answered, or it went away while this node registered."""
    known = knows_node(rospy.get_name())
    if known is not False:
        return bool(known)
    try:
        on_again(register_again())
        return True
    except (OSError, xmlrpc.client.Error, ValueError):
        return False             # the master went again meanwhile


def _register_until_known(on_again: Callable[[int], None]) -> None:
    """_register_if_unknown, asked again once a second for a while until it is done."""
    deadline = time.monotonic() + FOLLOW_PATIENCE
    while not rospy.is_shutdown() and not _register_if_unknown(on_again) and \
            time.monotonic() <= deadline:
        time.sleep(PERIOD)


def announce_again(count: int) -> None:
    """What a follower says when it registered again (its own log and rosout)."""
    rospy.logwarn(f"bite: a new ROS master; registered {count} topics and services again")


def follow_main_node(robot: str, on_again: Callable[[int], None] = announce_again
                     ) -> rospy.Subscriber:
    """Register again whenever `robot`'s main node says it registered with a new master:
    its `bite/masters` count changed since the one this process heard before. The first
    count heard is 1 (the master the main node started with) unless a master came since:
    this process may have started with the one before and connected just after, so it
    asks once. A respawned main node starts counting again: the change makes this
    process ask the master once, which knows it."""
    heard: List[int] = []

    def on_count(msg: UInt32) -> None:
        before = heard[0] if heard else FIRST_MASTER
        heard[:] = [msg.data]
        if msg.data != before:
            _register_until_known(on_again)

    return rospy.Subscriber(robot_name(robot, MASTERS_TOPIC), UInt32, on_count,
                            queue_size=1)
