"""The package's behaviour, with the mistake a first try may have: an import of a module
that does not exist (a typo, or a dependency not installed)."""
import bite_no_such_module  # noqa: F401  (the mistake)

from BehaviorBase import BehaviorBase


class Work(BehaviorBase):
    def run(self):
        self.update("Done", "True")
