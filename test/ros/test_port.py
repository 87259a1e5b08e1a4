"""bite_port on a package written for the original BITE, then the package run on ROS.

The package is bite_legacy (test/packages) as its author had it before porting: the
original's BehaviorBase.py and eval-based BehaviorLauncher.py, Python 2 integer division
in its allocation service, a Python 2 tool script. bite_port --check reports and changes
nothing; bite_port writes the two small files (backing up the old ones) and nothing else;
after the author's own Python 3 conversion of what it listed, the package runs.
"""
import hashlib
import os
import shutil
import subprocess

import pytest

from rosprocs import free_port

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))

LEGACY = os.path.join(ROOT, "test", "packages", "bite_legacy")
NAME = "bite_legacy_port"
OLD_BASE = '''import rospy
from bite.msg import InformMsg


class BehaviorBase:
    def __init__(self, robotName, behaviorName, params):
        self.pub = rospy.Publisher('/bite/broadcast', InformMsg, queue_size=10)
        print "behaviour", behaviorName
'''
OLD_LAUNCHER = '''#!/usr/bin/env python
import sys
from behaviors import *

robotName, behaviorName, params = sys.argv[1:4]
behavior = eval(behaviorName)(robotName, behaviorName, params)
behavior.run()
'''


def tree(folder):
    digests = {}
    for here, _dirs, files in os.walk(folder):
        for name in files:
            path = os.path.join(here, name)
            with open(path, "rb") as handle:
                digests[os.path.relpath(path, folder)] = hashlib.sha1(handle.read()).hexdigest()
    return digests


@pytest.fixture
def original(tmp_path):
    """A copy of bite_legacy as it was written for the original BITE."""
    package = tmp_path / NAME
    shutil.copytree(LEGACY, package)
    for path in [package / "package.xml", package / "CMakeLists.txt",
                 package / "launch" / "legacy.launch"]:
        path.write_text(path.read_text().replace("bite_legacy", NAME))
    (package / "src" / "BehaviorBase.py").write_text(OLD_BASE)
    (package / "src" / "BehaviorLauncher.py").write_text(OLD_LAUNCHER)
    allocate = package / "src" / "Allocate.py"
    allocate.write_text(allocate.read_text().replace("len(team) // 2", "len(team) / 2"))
    (package / "src" / "tools").mkdir()
    (package / "src" / "tools" / "report.py").write_text('print "the team is done"\n')
    return package


def port(*args):
    return subprocess.run(["rosrun", "bite", "bite_port", *args], capture_output=True,
                          text=True, timeout=60)


def test_check_reports_with_file_and_line_and_changes_nothing(original):
    before = tree(original)
    done = port("--check", str(original))
    assert done.returncode == 1, done.stdout + done.stderr
    out = done.stdout
    assert "would rewrite src/BehaviorBase.py" in out
    assert "would rewrite src/BehaviorLauncher.py" in out
    line = [n for n, text in enumerate(open(original / "src" / "Allocate.py"), start=1)
            if "len(team) / 2" in text][0]
    assert f"src/Allocate.py:{line}: warning: '/' is true division in Python 3" in out
    assert "src/tools/report.py:1: error: not Python 3" in out
    assert "src/behaviors.py:" in out and "rospy.sleep in a behaviour works" in out
    assert tree(original) == before, "--check changes no file"


def test_port_writes_the_two_files_keeps_backups_and_touches_nothing_else(original):
    before = tree(original)
    done = port(str(original))
    assert done.returncode == 0, done.stdout + done.stderr
    after = tree(original)
    changed = {p for p in after if before.get(p) != after[p]}
    assert changed == {"src/BehaviorBase.py", "src/BehaviorLauncher.py",
                       "src/BehaviorBase.py.orig", "src/BehaviorLauncher.py.orig"}
    assert (original / "src" / "BehaviorBase.py.orig").read_text() == OLD_BASE
    launcher = (original / "src" / "BehaviorLauncher.py").read_text()
    for behavior in ("Start", "Count", "Split", "Side"):
        assert f'"{behavior}": "behaviors:{behavior}"' in launcher
    assert "eval(" not in launcher and os.access(original / "src" / "BehaviorLauncher.py",
                                                 os.X_OK)
    assert len((original / "src" / "BehaviorBase.py").read_text().splitlines()) < 12
    assert "rewrote" not in port(str(original)).stdout, "a second run has nothing to do"


def test_the_ported_package_runs_after_its_python_3_conversion(original, tmp_path):
    assert port(str(original)).returncode == 0
    # the author's part: the Python 3 conversion of what bite_port listed
    allocate = original / "src" / "Allocate.py"
    allocate.write_text(allocate.read_text().replace("len(team) / 2", "len(team) // 2"))
    (original / "src" / "tools" / "report.py").write_text('print("the team is done")\n')
    assert port("--check", str(original)).returncode == 0
    result = tmp_path / "result"
    run = tmp_path / "run.launch"
    run.write_text(f'''<launch>
  <include file="{original}/launch/legacy.launch"/>
  <node name="mission" pkg="bite" type="bite_mission" required="true" output="screen"
        args="--team r0,r1,r2 --result {result}"/>
</launch>''')
    env = dict(os.environ, ROS_PACKAGE_PATH=f"{tmp_path}:{os.environ['ROS_PACKAGE_PATH']}")
    done = subprocess.run(["roslaunch", "-p", str(free_port()), str(run)], env=env,
                          capture_output=True, text=True, timeout=180)
    assert result.exists(), done.stdout[-3000:] + done.stderr[-2000:]
    assert result.read_text().startswith("OK"), result.read_text() + done.stdout[-3000:]
