<?xml version="1.0"?>
<package format="3">
  <name>bite_broken</name>
  <version>0.1.0</version>
  <description>
    A user's first mission with a mistake in it, for bite's tests: its one behaviour's
    module imports a module that does not exist, so every robot's behaviour gives up.
  </description>
  <maintainer email="dev@example.com">BITE for ROS developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bite</exec_depend>
  <exec_depend>rospy</exec_depend>
</package>
