"""Initialize: counts the robots that reached the destination."""
from BehaviorBase import BehaviorBase


class Initialize(BehaviorBase):
    """Sets AllRobotsReachedDestination once every member of its team has reported."""

    def __init__(self, robotName, behaviorName, params=()):
        super().__init__(robotName, behaviorName, params)
        self.reached = set()
        self.done = False

    def onReceive(self, key, value):
        if key != "ReachedDestination" or self.done:
            return
        self.reached.add(value)
        self.log(f"{value} reached the destination ({len(self.reached)} of {len(self.team)})")
        if set(self.team) <= self.reached:
            self.done = True
            self.update("AllRobotsReachedDestination", "True")
