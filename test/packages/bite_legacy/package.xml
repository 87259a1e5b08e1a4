<?xml version="1.0"?>
<package format="3">
  <name>bite_legacy</name>
  <version>0.1.0</version>
  <description>
    A package in the original BITE's style (root-namespace launch file, its own Allocate.py
    and Vote.py at /bite/&lt;robot&gt;/..., behaviours that use ROS in __init__), for bite's tests.
  </description>
  <maintainer email="dev@example.com">BITE for ROS developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bite</exec_depend>
  <exec_depend>rospy</exec_depend>
</package>
