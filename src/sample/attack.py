"""Attack: the parent of the two flanks; it only listens."""
from BehaviorBase import BehaviorBase


class Attack(BehaviorBase):
    def run(self):
        self.log("attacking with " + ", ".join(self.team))
