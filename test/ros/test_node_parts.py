"""Parts of the ROS nodes that need rospy and roslaunch but no master."""
import time

import roslaunch.pmon

from bite.messages import (CallVote, EngineEvent, Entry, Send, StartEntry, StopEntry,
                           TeamMsg)
from bite.ros import slow_process_monitor
from bite.ros.bite_node import urgency


def test_a_batch_runs_ready_and_the_vote_call_first_and_the_heartbeat_last():
    entry = Entry("e1", "a", ("r1", "r2"))
    beat = Send(TeamMsg(sender="r1", kind="HEARTBEAT"))
    ready = Send(TeamMsg(sender="r1", kind="READY", barrier="next:e1"))
    stop = StopEntry(entry, "Toggler", "'a' terminated")
    event = EngineEvent("STOP", "a", "Toggler", entry.team, "", "e1")
    call = CallVote(1, "vote", ("b",), entry.team)
    start = StartEntry(entry, "Toggler")
    batch = [beat, stop, event, ready, start, call]
    assert sorted(batch, key=urgency) == [ready, call, stop, event, start, beat], \
        "teammates' messages and the call first, local actions in the engine's order"


def test_the_process_monitor_sleeps_the_slower_period_and_keeps_its_clock():
    slow_process_monitor.slow_down()
    slow_process_monitor.slow_down()            # a second spawner in one process
    began = time.monotonic()
    roslaunch.pmon.time.sleep(0.1)              # what its loop asks for each round
    assert time.monotonic() - began >= slow_process_monitor.PERIOD * 0.95
    assert abs(roslaunch.pmon.time.time() - time.time()) < 1.0
    began = time.monotonic()
    time.sleep(0.01)                            # the rest of the process is untouched
    assert time.monotonic() - began < slow_process_monitor.PERIOD
