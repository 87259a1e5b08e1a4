<?xml version="1.0"?>
<package format="3">
  <name>bite_zones</name>
  <version>0.1.0</version>
  <description>
    A user's mission, written the way bite's README says, for bite's tests: four pickers
    each search their own zone while the last robot guards; its own allocation service.
  </description>
  <maintainer email="dev@example.com">BITE for ROS developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bite</exec_depend>
  <exec_depend>rospy</exec_depend>
</package>
