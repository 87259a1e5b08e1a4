"""A node that serves the standard methods as BITE.py does with robot.launch's
`services:=true` (bite.ros.nodes.services_node.serve_in_main_node), without a mission around
it: test_standard_methods calls its services as any user's tool would."""
import sys

import rospy

from bite.ros.nodes.services_node import serve_in_main_node

if __name__ == "__main__":
    rospy.init_node(f"bite_{sys.argv[1]}_main_node")
    _services, _local = serve_in_main_node(sys.argv[1])
    rospy.spin()
