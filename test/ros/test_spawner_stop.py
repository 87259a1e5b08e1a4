"""A behaviour process still alive a grace period after its stop is killed, and the
robot says which it was: one still starting, which could not have heard the stop yet
(across a lossy link a process's registration with the master can outlast the grace;
calling that "ignored the stop message" sent users looking for a bug in their
behaviour), or one that was listening for it (the stubborn rostest: events_check.py)."""
import pathlib

from rosprocs import HelperNodes, wait_until

NODE = str(pathlib.Path(__file__).with_name("spawner_node.py"))


def test_a_process_stopped_while_it_starts_is_not_said_to_have_ignored_the_stop(
        tmp_path, free_port):
    with HelperNodes(NODE, tmp_path, free_port, "/test_spawner_stop",
                     ROS_NAMESPACE="/robot1") as nodes:
        nodes.start("at-once", "0.05")
        assert wait_until(lambda: "killed:" in nodes.said("at-once"), 90), \
            nodes.said("at-once")
        assert "killed: was still starting (not yet listening for its stop message) " \
               "0.05 s after its stop" in nodes.said("at-once")
