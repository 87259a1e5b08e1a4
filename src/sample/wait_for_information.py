"""WaitForInformation: counts EnemyFound reports and sets Attack at the fifth."""
from BehaviorBase import BehaviorBase

REPORTS_NEEDED = 5


class WaitForInformation(BehaviorBase):
    def __init__(self, robotName, behaviorName, params=()):
        super().__init__(robotName, behaviorName, params)
        self.reports = 0

    def onReceive(self, key, value):
        if key != "EnemyFound":
            return
        self.reports += 1
        self.log(f"report {self.reports} of {REPORTS_NEEDED} (from {value})")
        if self.reports == REPORTS_NEEDED:
            self.update("Attack", "True")
