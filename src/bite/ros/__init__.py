"""The thin ROS shell around the pure core: the nodes, the team link, the processes, and the
names, settings and conversions they share."""
from bite.ros.process import lean  # noqa: F401  (first, before rospy: see bite.ros.process.lean)
