"""A ROS master started again on the same URI: tell it again what this process has.

rospy tells the master about a node once, in init_node, and about each topic and service
once, when it is made. A master that is restarted (roscore ended, the master's machine
rebooted) answers on the same URI but knows nothing of them, so no new connection to this
node could be made: no new behaviour would hear its control topic, find the knowledge
base's services or reach an allocation service. Connections made before keep working.
`register_again` walks rospy's own tables of publications, subscriptions and services and
registers each again; for each subscription the master's list of publishers is handed to
this node's slave API (publisherUpdate), which connects to any it lacks. `keep_registered`
watches for a master that no longer knows this node, once a second, in every BITE
process that does not run the main node's own watch (bite.ros.master_watch).
"""
from __future__ import annotations

import threading
import xmlrpc.client
from typing import Any, Callable, Dict, Optional

import rospy
from rospy.impl.registration import get_service_manager, get_topic_manager

from bite.ros.master_watch import PERIOD, knows_node, master_proxy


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
            if knows_node(rospy.get_name()) is False:
                try:
                    on_again(register_again())
                except (OSError, xmlrpc.client.Error, ValueError):
                    pass         # the master went again meanwhile: next time
    threading.Thread(target=loop, name="keep-registered", daemon=True).start()
    return stop
