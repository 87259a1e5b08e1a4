"""Tests that need the built workspace and ROS (make test sources both)."""
import os
import sys

import pytest

import bite
from rosprocs import free_port


def _see_generated_messages() -> None:
    """The unit tests, collected first in one pytest run, import `bite` from src/, which
    lacks the generated bite.msg and bite.srv; the workspace's copy has them. Let the
    package also look in the workspace, as catkin's own generated __init__ does."""
    for entry in sys.path:
        generated = os.path.join(entry, "bite")
        if os.path.isfile(os.path.join(generated, "msg", "__init__.py")) and \
                generated not in bite.__path__:
            bite.__path__.append(generated)


_see_generated_messages()


@pytest.fixture(name="free_port")
def free_port_fixture():
    """A TCP port nobody listens on, for a master of the test's own."""
    return free_port()
