<?xml version="1.0"?>
<package format="3">
  <name>bite</name>
  <version>0.1.0</version>
  <description>
    BITE, the Bar-Ilan Teamwork Engine, on ROS 1: one hierarchical plan run by a team of
    robots, with team synchronisation before allocation and voting, and knowledge routed to
    the robots whose behaviours need it. A port of BITE by G. A. Kaminka and I. Frenkel
    (Bar-Ilan University; AAAI-05, ICRA-07).
  </description>
  <maintainer email="dev@example.com">BITE for ROS developers</maintainer>
  <license file="LICENSE">BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend condition="$ROS_PYTHON_VERSION == 3">python3-setuptools</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>std_msgs</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <build_export_depend>std_msgs</build_export_depend>

  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>roslib</exec_depend>
  <exec_depend>rostest</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- bite_sim also needs the Python package greenlet, which has no rosdep key: it says
       so when it is missing; tools/setup.sh (make build) installs python3-greenlet -->

  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
</package>
