"""The thin ROS shell around the pure core: conversions, team channel, spawner, nodes."""
