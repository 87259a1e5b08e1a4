"""AttackFromSide: attacks from its side for 3-23 s; the first to finish wins."""
from BehaviorBase import BehaviorBase
from sample import rng


class AttackFromSide(BehaviorBase):
    def run(self):
        side = self.params[0] if self.params else "?"
        odd_at_start = self.getKnowledge("OddNumberOfEnemiesDestroyed")
        self.log(f"attacking from the {side}")
        if not self.sleep(rng(self).uniform(3, 23)):
            return
        if self.getKnowledge("EnemyDestroyed") == "True":
            return
        self.update("Attack", "False")
        self.update("AllRobotsReachedDestination", "False")
        odd = self.getKnowledge("OddNumberOfEnemiesDestroyed")
        if odd == odd_at_start:
            self.update("OddNumberOfEnemiesDestroyed", "False" if odd == "True" else "True")
        self.log(f"enemy destroyed from the {side}")
        self.update("EnemyDestroyed", "True")
