"""The thin ROS shell around the pure core: conversions, team channel, spawner, nodes."""
from bite.ros import lean  # noqa: F401  (first, before rospy: see bite.ros.lean)
