"""Behaviours in the original BITE's style (converted to Python 3 and nothing else):
ROS used in __init__, the team counted from getKnowledge('Team'), rospy.sleep loops."""
import rospy

from BehaviorBase import BehaviorBase


class Start(BehaviorBase):
    pass


class Count(BehaviorBase):
    """Says hello from __init__ and counts the team's hellos until all have come."""

    def __init__(self, robotName, behaviorName, params):
        BehaviorBase.__init__(self, robotName, behaviorName, params)
        self.size = self.getKnowledge('Team').count(',') + 1
        self.heard = set()
        self.update('Hello', '%s:%d' % (robotName, self.size))

    def onReceive(self, key, value):
        if key == 'Hello':
            self.heard.add(value.split(':')[0])

    def run(self):
        while not rospy.is_shutdown() and len(self.heard) < self.size:
            rospy.sleep(0.2)
        self.update('Counted', 'True')


class Split(BehaviorBase):
    """Loops with rospy.sleep until BITE stops it (the original's way of waiting)."""

    def run(self):
        while not rospy.is_shutdown():
            rospy.sleep(0.5)


class Side(BehaviorBase):
    """Tells the other side where it attacks from (the original's broadcast), then ends
    the split."""

    def run(self):
        rospy.loginfo('%s attacks from the %s', self.robotName, self.params[0])
        others = [r for r in ('r0', 'r1', 'r2') if r not in self.team]
        self.broadcast(others, 'Flank', self.params[0])
        rospy.sleep(1.0)
        self.update('SideDone', 'True')
