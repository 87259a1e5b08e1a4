"""SearchEnemy: reports EnemyFound every 3-13 s until Attack is set."""
from BehaviorBase import BehaviorBase
from sample import rng


class SearchEnemy(BehaviorBase):
    def run(self):
        random = rng(self)
        while self.sleep(random.uniform(3, 13)):
            if self.getKnowledge("Attack") == "True":
                return
            self.log("enemy found")
            self.update("EnemyFound", self.robotName)
