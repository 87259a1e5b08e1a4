"""What runs a behaviour, apart from ROS: its class found from a launcher's BEHAVIORS
(`load`) and the note a crashed process leaves (`crashnote`). The class users subclass is
`bite.behaviorbase`."""
