"""Initialize: counts the robots that reached the destination."""
from BehaviorBase import BehaviorBase


class Initialize(BehaviorBase):
    """Sets AllRobotsReachedDestination once every member of its team has reported. The
    team is the one it has now: when a teammate is declared failed mid-move, the entry
    goes on without it (onReceive('Team', ...)), and the others need not wait for it."""

    def __init__(self, robotName, behaviorName, params=()):
        super().__init__(robotName, behaviorName, params)
        self.reached = set()
        self.done = False

    def onReceive(self, key, value):
        if self.done:
            return
        if key == "ReachedDestination":
            self.reached.add(value)
            self.log(f"{value} reached the destination ({len(self.reached)} of "
                     f"{len(self.team)})")
        elif key != "Team":
            return
        if set(self.team) <= self.reached:
            self.done = True
            self.update("AllRobotsReachedDestination", "True")
