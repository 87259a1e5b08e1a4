"""BITE, the Bar-Ilan Teamwork Engine: the pure core (no rospy imports here).

The ROS shell lives in `bite.ros`; everything else is plain Python so that the same engine
runs on real ROS and in the in-process simulation (`bite.sim`).
"""
