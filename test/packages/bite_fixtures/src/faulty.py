"""Behaviours for the failure tests: one crashes, one ignores the stop message."""
import time

from bite.behaviorbase import BehaviorBase


class Crash(BehaviorBase):
    """Raises in run(): BITE sees the exit code, restarts it, then reports it failed."""

    def run(self):
        self.update("CrashStarted", self.robotName)
        raise RuntimeError("this behaviour crashes on purpose")


class Stubborn(BehaviorBase):
    """Hangs in onTerminate, so the process never ends itself: BITE must kill it."""

    def run(self):
        self.update("StubbornStarted", self.robotName)

    def onTerminate(self):
        while True:
            time.sleep(0.05)


class Finish(BehaviorBase):
    """Sets Done after /bite/finish_after plan seconds (default 3): ends the test plans."""

    def run(self):
        if self.sleep(float(self.getParam("/bite/finish_after", 3.0))):
            self.update("Done", "True")
