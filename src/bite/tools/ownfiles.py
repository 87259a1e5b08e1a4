"""Where bite's own files are: the sample's plan, and the files users copy.

Run from the source tree (`make`, the tests, a catkin devel space, whose Python relays to
the source) they sit beside the Python package: the package root holds plan.xml and
dependencies.xml, its src/ the BehaviorLauncher.py and BehaviorBase.py users copy. From
an install space (`catkin_make install`) the Python package lives under
lib/python3/dist-packages, and the files are where CMakeLists.txt installs them: plan.xml
in share/bite, the launcher and BehaviorBase.py in lib/bite, both under the install
prefix this Python package is installed in. (Found from this file, not through rospkg:
the core imports no ROS, and an install space always holds its files beside its Python.)
"""
from __future__ import annotations

import os
from typing import Optional

PACKAGE = "bite"
_ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


class NotInstalled(FileNotFoundError):
    """One of bite's own files is neither in a source tree nor installed."""


def source_tree() -> Optional[str]:
    """The package root when this bite runs from its source tree, else None."""
    marks = ("package.xml", "plan.xml", os.path.join("src", "BehaviorLauncher.py"))
    if all(os.path.isfile(os.path.join(_ROOT, mark)) for mark in marks):
        return _ROOT
    return None


def _install_prefix() -> Optional[str]:
    """The install space holding this bite: the folder above the Python package whose
    share/bite has bite's package.xml (lib/python3/dist-packages/bite/tools, this file's
    folder, sits five levels below it on Debian and Ubuntu; other layouts are a level or two
    deeper or shallower)."""
    here = os.path.dirname(os.path.realpath(__file__))
    for _ in range(7):
        here = os.path.dirname(here)
        if os.path.isfile(os.path.join(here, "share", PACKAGE, "package.xml")):
            return here
    return None


def _installed(where: str, name: str) -> str:
    prefix = _install_prefix()
    path = os.path.join(prefix, where, PACKAGE, name) if prefix else ""
    if not os.path.isfile(path):
        raise NotInstalled(
            f"bite's {name} is not found: neither a source tree of bite nor an installed "
            "bite package holds it (run catkin_make install again)")
    return path


def package_dir() -> str:
    """The directory with the sample's plan.xml and dependencies.xml (the source tree's
    root, or share/bite when installed)."""
    tree = source_tree()
    if tree is not None:
        return tree
    return os.path.dirname(_installed("share", "plan.xml"))


def program(name: str) -> str:
    """One of the files installed beside bite's programs: BehaviorLauncher.py or
    BehaviorBase.py (the source tree's src/, or lib/bite when installed)."""
    tree = source_tree()
    if tree is not None:
        return os.path.join(tree, "src", name)
    return _installed("lib", name)
