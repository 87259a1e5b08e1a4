"""A robot's spawner as a process of its own, for test_spawner_stop: it starts the
bite_fixtures package's Stubborn behaviour, stops it as the process starts (it cannot
yet listen for the stop) with a grace of GRACE seconds, and prints what the spawner says
of the process it had to kill (`spawner_node.py at-once GRACE`)."""
import sys
import time

import bite.ros  # noqa: F401  (bite's lean imports, as every BITE process)
import rospy

from bite.team.messages import Entry
from bite.ros.link.writer import Writer
from bite.ros.process.spawner import Spawner


def main() -> None:
    grace = float(sys.argv[2])
    rospy.init_node("bite", disable_signals=True)
    spawner = Spawner("robot1", "bite_fixtures", Writer(), grace)
    entry = Entry("e1234567abcdef", "stubborn", ("robot1",))
    spawner.start(entry, "Stubborn")
    spawner.stop(entry)
    deadline = time.monotonic() + 60
    while not spawner.killed and spawner.pending() and time.monotonic() < deadline:
        spawner.poll()
        time.sleep(0.05)          # BITE.py's loop polls its processes so
    print("killed:", spawner.killed[0][1] if spawner.killed else "nothing", flush=True)
    spawner.shutdown()


if __name__ == "__main__":
    main()
