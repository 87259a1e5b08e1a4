<?xml version="1.0"?>
<package format="3">
  <name>bite_fixtures</name>
  <version>0.1.0</version>
  <description>
    The behaviours only bite's own tests and benchmarks run (one that crashes, one that
    ignores its stop, the benchmarks' writers and watchers), beside the sample's, so that
    neither bite's installed sample nor the BehaviorLauncher.py users copy carries them.
  </description>
  <maintainer email="dev@example.com">BITE for ROS developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bite</exec_depend>
  <exec_depend>rospy</exec_depend>
</package>
