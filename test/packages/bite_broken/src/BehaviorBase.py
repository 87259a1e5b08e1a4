"""BehaviorBase for your package's behaviours: copy this file into your package's src/.
Subclass it; override run(), onReceive() and/or onTerminate(). The class is bite's
`bite.behaviorbase` (its lifecycle is documented there; it imports no rospy, so bite_sim
runs it too), its ROS process `bite.ros.behavior`: this copy never needs copying again."""
from bite.behaviorbase import BehaviorBase  # noqa: F401


def launch(registry, argv):
    """The behaviour process; older launchers call it from here."""
    from bite.ros.behavior import launch as run_process
    return run_process(registry, argv)
