"""Unit tests run on the pure core from the source tree: no ROS, no build needed."""
import os
import sys

from hypothesis import settings

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "src"))

settings.register_profile("bite", deadline=None, max_examples=60)
settings.load_profile("bite")
