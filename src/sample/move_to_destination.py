"""MoveToDestination: drives for 3-13 s, then reports arrival."""
from BehaviorBase import BehaviorBase
from sample import rng


class MoveToDestination(BehaviorBase):
    def run(self):
        if self.sleep(rng(self).uniform(3, 13)):
            self.update("EnemyDestroyed", "False")
            self.update("ReachedDestination", self.robotName)
