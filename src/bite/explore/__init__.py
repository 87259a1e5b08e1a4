"""A few real engines on a network whose every step is chosen (no ROS, no simulation
clock): `world`, what the rule tables script and bite_explore will explore."""
