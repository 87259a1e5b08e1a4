"""Unit tests run on the pure core from the source tree: no ROS, no build needed.

Tests marked `long` (the rest of each seed sweep, test/unit/sweeps.py) run only with
BITE_LONG=1 (`make test-long`); without it they are left out, not counted as skipped."""
import os
import sys

from hypothesis import settings

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "src"))

settings.register_profile("bite", deadline=None, max_examples=60)
settings.load_profile("bite")


def pytest_configure(config):
    config.addinivalue_line("markers", "long: the long part of a sweep (make test-long)")


def pytest_collection_modifyitems(config, items):
    if os.environ.get("BITE_LONG") == "1":
        return
    long = [item for item in items if item.get_closest_marker("long")]
    if long:
        config.hook.pytest_deselected(items=long)
        items[:] = [item for item in items if not item.get_closest_marker("long")]
