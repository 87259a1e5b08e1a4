"""The mission's behaviours: pickers search their own zone and count the team's reports;
the guard ends the mission once every zone is searched."""
from BehaviorBase import BehaviorBase


class Mission(BehaviorBase):
    """The root: everyone runs it; nothing to do but wait."""


class Pick(BehaviorBase):
    """Searches the zone its allocation gave this robot, reports it, and counts its
    teammates' reports: once every picker of its sub-team reported, the zones are done."""

    def __init__(self, robotName, behaviorName, params=()):
        super().__init__(robotName, behaviorName, params)
        self.reported = {}

    def run(self):
        zone = self.params[0]
        self.log(f"searching {zone} with {len(self.team)} pickers")
        if self.sleep(2):
            self.update("ZoneSearched", f"{self.robotName}:{zone}")

    def onReceive(self, key, value):
        if key != "ZoneSearched":
            return
        robot, _, zone = value.partition(":")
        self.reported[robot] = zone
        self.log(f"{robot} searched {zone} ({len(self.reported)} of {len(self.team)})")
        if set(self.team) <= set(self.reported):
            self.update("ZonesSearched", "True")


class Search(BehaviorBase):
    """The leaf under pick (allocated to all pickers together)."""


class Guard(BehaviorBase):
    """Guards until the pickers are done, then ends the mission."""

    def onReceive(self, key, value):
        if key == "ZonesSearched" and value == "True":
            self.update("MissionDone", "True")
