"""bite.ros.process.lean: BITE's processes import rospy and roslaunch without numpy, setuptools
and pyparsing, and with ssl, xml.dom.minidom, html and multiprocessing put off until their
first use (bite.ros.process.standin), and whatever wants them later still gets them."""
import json
import subprocess
import sys

import pytest

PROBE = """
import json, sys
hooked = any(type(f).__name__ == "DistutilsMetaFinder" for f in sys.meta_path)
import bite.ros, rospy, roslaunch, rosclean
seen = {"hooked": hooked, "numpy": "numpy" in sys.modules,
        "pyparsing": "pyparsing" in sys.modules,
        "setuptools": "setuptools" in sys.modules,
        "pkg_resources": "pkg_resources" in sys.modules,
        "find_executable": rosclean.find_executable("sh")}
from catkin_pkg.condition import evaluate_condition
seen["condition"] = evaluate_condition("$ROS_VERSION == 1 and $X != 2", {"ROS_VERSION": "1", "X": "3"})
import catkin_pkg.condition
seen["condition_module"] = catkin_pkg.condition.__file__
seen["package_parsed"] = __import__("catkin_pkg.package").package.parse_package_string(
    '<package format="3"><name>p</name><version>1.0.0</version><description>d</description>'
    '<maintainer email="maintainer@example.com">m</maintainer><license>BSD</license>'
    '<depend condition="$ROS_VERSION == 2">rclpy</depend></package>').name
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


def test_rospy_comes_without_pyparsing_and_conditions_still_evaluate():
    seen = probe()
    assert seen["pyparsing"] is False, seen
    assert seen["condition"] is True, seen
    assert seen["condition_module"].endswith("catkin_pkg/condition.py"), seen
    assert seen["package_parsed"] == "p", seen


DEFERRED_PROBE = """
import json, sys
import bite.ros, rospy, bite.ros.behavior
from bite.ros.process.lean import DEFERRED
seen = {"deferred": {n: type(sys.modules[n]).__name__ for n in DEFERRED}}
import http.client
seen["https"] = hasattr(http.client, "HTTPSConnection")
import ssl
seen["ssl"] = ssl.create_default_context().verify_mode == ssl.CERT_REQUIRED
import html.parser
seen["html"] = [html.escape("<a>"), html.parser.HTMLParser.__name__]
from multiprocessing import cpu_count
import multiprocessing.pool
seen["multiprocessing"] = [cpu_count() > 0, multiprocessing.pool.Pool.__name__]
import xml.dom.minidom
seen["minidom"] = xml.dom.minidom.parseString("<a b='1'/>").documentElement.getAttribute("b")
seen["after"] = {n: type(sys.modules[n]).__name__ for n in DEFERRED}
print(json.dumps(seen))
"""


def test_rarely_used_modules_wait_for_their_first_use_and_then_work_as_usual():
    done = subprocess.run([sys.executable, "-c", DEFERRED_PROBE], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    seen = json.loads(done.stdout.strip().splitlines()[-1])
    assert set(seen["deferred"].values()) == {"StandIn"}, seen
    assert seen["https"] and seen["ssl"], seen
    assert seen["html"] == ["&lt;a&gt;", "HTMLParser"], seen
    assert seen["multiprocessing"] == [True, "Pool"], seen
    assert seen["minidom"] == "1", seen
    assert set(seen["after"].values()) == {"module"}, seen
