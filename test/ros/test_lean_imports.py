"""bite.ros.lean: BITE's processes import rospy and roslaunch without numpy and setuptools,
and a behaviour that wants either still gets it."""
import json
import subprocess
import sys

import pytest

PROBE = """
import json, sys
hooked = any(type(f).__name__ == "DistutilsMetaFinder" for f in sys.meta_path)
import bite.ros, rospy, roslaunch, rosclean
seen = {"hooked": hooked, "numpy": "numpy" in sys.modules,
        "setuptools": "setuptools" in sys.modules,
        "pkg_resources": "pkg_resources" in sys.modules,
        "find_executable": rosclean.find_executable("sh")}
try:
    import setuptools, distutils.core
    seen["setuptools_later"] = setuptools.__name__
    seen["distutils_later"] = distutils.core.__file__
except Exception as error:
    seen["setuptools_later"] = repr(error)
print(json.dumps(seen))
"""


def probe() -> dict:
    done = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_rospy_comes_without_numpy():
    assert probe()["numpy"] is False


def test_roslaunch_comes_without_setuptools_and_rosclean_still_finds_programs():
    seen = probe()
    if not seen["hooked"]:
        pytest.skip("this Python has no setuptools distutils hook to keep out of the way")
    assert seen["setuptools"] is False and seen["pkg_resources"] is False, seen
    assert seen["find_executable"] and seen["find_executable"].endswith("/sh"), seen


def test_setuptools_imported_afterwards_still_works():
    seen = probe()
    if not seen["hooked"]:
        pytest.skip("this Python has no setuptools distutils hook")
    assert seen["setuptools_later"] == "setuptools", seen
    assert "setuptools" in seen["distutils_later"], seen
