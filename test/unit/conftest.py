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


def sweep_cost(item) -> int:
    """Robot-seeds a sweep item simulates (seeds × robots), 0 for any other test. The
    longest go first, so that two workers end together instead of one running the
    longest sweep alone at the end (with BITE_LONG=1 that tail was eight minutes)."""
    params = getattr(getattr(item, "callspec", None), "params", {})
    seeds = params.get("seeds")
    if not isinstance(seeds, range):
        return 0
    robots = params.get("n")
    return len(seeds) * (robots if isinstance(robots, int) else 1)


def pytest_collection_modifyitems(config, items):
    items.sort(key=sweep_cost, reverse=True)        # stable: the rest keep their order
    if os.environ.get("BITE_LONG") == "1":
        return
    long = [item for item in items if item.get_closest_marker("long")]
    if long:
        config.hook.pytest_deselected(items=long)
        items[:] = [item for item in items if not item.get_closest_marker("long")]
