"""Patrol: the parent of searching and waiting; it only listens."""
from BehaviorBase import BehaviorBase


class Patrol(BehaviorBase):
    pass
