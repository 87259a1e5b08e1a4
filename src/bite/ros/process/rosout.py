"""A work-around for rospy's logging, which otherwise asks the master on every message.

rospy's /rosout handler reads `/rosout_disable_topics_generation` with get_param_cached,
but an unset parameter is never cached (rospy 1.15 `ParamServerCache.get` treats the
empty answer as missing), so every rospy.loginfo of every node costs one XML-RPC call
to the one master, about 1 ms each, and the master is busiest exactly when a team
decides. Setting the parameter to its default, false, once makes the cache hold it.
"""
from __future__ import annotations

import rospy

PARAM = "/rosout_disable_topics_generation"


def cache_rosout_setting() -> None:
    """Give the parameter its default value if nobody set it (launch files may)."""
    try:
        if not rospy.has_param(PARAM):
            rospy.set_param(PARAM, False)
    except Exception as error:  # noqa: BLE001 - only a speed-up; logging works anyway
        rospy.logdebug("bite: could not set %s: %s", PARAM, error)
