"""The sample mission's behaviours (docs/algorithm.md §4), race-free at any time scale.

Each resets what a later condition test depends on before the update that leads to that
test: MoveToDestination clears EnemyDestroyed before reporting; the AttackFromSide that
destroys the enemy clears Attack and AllRobotsReachedDestination before EnemyDestroyed, and
toggles OddNumberOfEnemiesDestroyed only if nobody toggled it this round. Random timings
come from `/bite/seed`, so a seeded run repeats. The simulation (bite.sim.simulation) runs these same
classes on its virtual clock, with its seed as `/bite/seed`.
"""
import random


def rng(behavior) -> random.Random:
    """A random source per robot, behaviour and entry, from the global /bite/seed."""
    seed = behavior.getParam("/bite/seed", 0)
    return random.Random(f"{seed}:{behavior.robotName}:{behavior.behaviorName}:"
                         f"{behavior.entry}")
