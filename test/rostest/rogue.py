#!/usr/bin/env python3
"""A rogue node on the team channel, for the authentication rostest.

It forges what would wreck the sample mission if believed (Attack=True and EnemyDestroyed
from a real teammate's name, READYs for made-up and real barriers, a stranger's
messages), and replays real messages it recorded a few seconds earlier. With the team key
set, none of it may change the team's knowledge or decisions.
"""
import sys
import time

import rospy
from bite.msg import Fact, TeamMessage


def main() -> int:
    rospy.init_node("rogue")
    recorded = []
    pub = rospy.Publisher("/bite/team", TeamMessage, queue_size=100)
    rospy.Subscriber("/bite/team", TeamMessage,
                     lambda m: recorded.append(m) if m.sender != "robot9" else None)
    time.sleep(3.0)
    sent = 0
    deadline = time.time() + float(rospy.myargv(sys.argv)[1] if len(sys.argv) > 1 else 60)
    while not rospy.is_shutdown() and time.time() < deadline:
        now = rospy.Time.now()
        forged_fact = TeamMessage(stamp=now, sender="robot2", kind="FACT", counter=10**15,
                                  recipients=["robot1", "robot3"], seqs=[1, 1],
                                  facts=[Fact(key="Attack", value="True", origin="robot2",
                                              clock=10**9),
                                         Fact(key="EnemyDestroyed", value="True",
                                              origin="robot2", clock=10**9)])
        forged_ready = TeamMessage(stamp=now, sender="robot3", kind="READY", counter=10**15,
                                   barrier="next:000000000000", team=["robot3"],
                                   facts=[Fact(key="Attack", value="True", origin="robot3",
                                               clock=10**9)])
        stranger = TeamMessage(stamp=now, sender="robot9", kind="READY",
                               barrier="expand:x", team=["robot9"])
        for msg in (forged_fact, forged_ready, stranger):
            pub.publish(msg)
            sent += 1
        for msg in list(recorded[:20]):
            pub.publish(msg)     # replays: a valid tag, an old counter
            sent += 1
        time.sleep(0.2)
    rospy.loginfo("rogue: sent %d forged or replayed messages", sent)
    return 0


if __name__ == "__main__":
    sys.exit(main())
