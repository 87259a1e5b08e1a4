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
    # many packages of the original's time have one (a catkin_python_setup left-over); with
    # it, 2to3's import fixer takes BehaviorBase.py for a sibling module of a package
    (package / "src" / "__init__.py").write_text("")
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


def lib2to3(*paths):
    """The README's step 4: 2to3 with all its default fixers, written in place."""
    done = subprocess.run(["/usr/bin/python3", "-m", "lib2to3", "-w", "-n", *map(str, paths)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    return done


def test_2to3_makes_the_base_class_import_relative_and_the_launcher_loads_it(original):
    """2to3's import fixer rewrites `from BehaviorBase import BehaviorBase` into the
    relative form (BehaviorBase.py sits next to the file); the launcher loads both."""
    assert port(str(original)).returncode == 0
    lib2to3(*sorted((original / "src").glob("*.py")))
    assert "from .BehaviorBase import BehaviorBase" in \
        (original / "src" / "behaviors.py").read_text()
    assert port("--check", str(original)).returncode == 1   # tools/report.py: Python 2


def test_check_fails_for_a_behaviour_that_cannot_be_imported_naming_file_and_line(original):
    assert port(str(original)).returncode == 0
    behaviors = original / "src" / "behaviors.py"
    lines = behaviors.read_text().splitlines()
    at = next(n for n, text in enumerate(lines) if text.startswith("from BehaviorBase"))
    lines.insert(at + 1, "import bite_no_such_module")
    behaviors.write_text("\n".join(lines) + "\n")
    (original / "src" / "tools" / "report.py").write_text('print("the team is done")\n')
    allocate = original / "src" / "Allocate.py"
    allocate.write_text(allocate.read_text().replace("len(team) / 2", "len(team) // 2"))
    done = port("--check", str(original))
    assert done.returncode == 1, done.stdout
    assert f"src/behaviors.py:{at + 2}: error: behaviour 'Start' (behaviors:Start) cannot " \
        "be imported: ModuleNotFoundError: No module named 'bite_no_such_module'" in \
        done.stdout, done.stdout


def test_the_ported_package_runs_after_the_readmes_steps(original, tmp_path):
    """README "Porting a package from the original BITE", step for step: --check, the
    port, 2to3 on the package's own code, `//` where --check says, --check exits 0, run
    the package's own launch file. No line is edited by hand beyond what --check lists."""
    assert port("--check", str(original)).returncode == 1
    assert port(str(original)).returncode == 0
    listed = port("--check", str(original)).stdout
    # step 4: the Python 3 conversion of the package's own code: 2to3 on every file of
    # src/ and on each file --check calls not Python 3, then `//` where --check says
    python2 = [line.split(":", 1)[0] for line in listed.splitlines()
               if ": error: not Python 3" in line]
    assert python2 == ["src/tools/report.py"], listed
    lib2to3(*sorted((original / "src").glob("*.py")), *[original / p for p in python2])
    allocate = original / "src" / "Allocate.py"
    assert "src/Allocate.py:" in listed and "use '//'" in listed
    allocate.write_text(allocate.read_text().replace("len(team) / 2", "len(team) // 2"))
    check = port("--check", str(original))
    assert check.returncode == 0, check.stdout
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
