"""`bite_create_pkg NAME [DIR]`: a new catkin package that runs its own BITE mission.

It follows the user guide: package.xml and CMakeLists.txt depending on bite, a plan.xml and
dependencies.xml with two behaviours, BehaviorBase.py and BehaviorLauncher.py copied from
this package (the launcher's registry filled in), the behaviours themselves, a launch file
for N robots that includes bite's robot.launch, and a rostest of the mission.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
from typing import Dict, List, Optional

from bite.tools.ownfiles import NotInstalled, program


PACKAGE_XML = """<?xml version="1.0"?>
<package format="3">
  <name>{name}</name>
  <version>0.1.0</version>
  <description>A BITE team mission: {name}.</description>
  <maintainer email="dev@example.com">{name} developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>bite</exec_depend>
  <exec_depend>rospy</exec_depend>
  <test_depend>rostest</test_depend>
</package>
"""

CMAKE = """cmake_minimum_required(VERSION 3.0.2)
project({name})

find_package(catkin REQUIRED)
catkin_package()

catkin_install_python(PROGRAMS src/BehaviorLauncher.py
  DESTINATION ${{CATKIN_PACKAGE_BIN_DESTINATION}}
)
install(FILES src/BehaviorBase.py src/explore.py src/scan.py
  DESTINATION ${{CATKIN_PACKAGE_BIN_DESTINATION}}
)
install(FILES dependencies.xml plan.xml
  DESTINATION ${{CATKIN_PACKAGE_SHARE_DESTINATION}}
)
install(DIRECTORY launch
  DESTINATION ${{CATKIN_PACKAGE_SHARE_DESTINATION}}
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/mission.test)
endif()
"""

PLAN = """<?xml version="1.0"?>
<!-- The team explores: every robot scans once; when all have, the mission ends. -->
<data>
  <nodes>
    <node nodeName="explore">
      <behaviorName>Explore</behaviorName>
      <allocateMethod>allocate_all</allocateMethod>
      <voteMethod></voteMethod>
      <termCond>Explored</termCond>
    </node>
    <node nodeName="scan">
      <behaviorName>Scan</behaviorName>
      <allocateMethod></allocateMethod>
      <voteMethod></voteMethod>
    </node>
  </nodes>
  <heirarchicalEdges>
    <heirarchicalEdge from="explore" to="scan"/>
  </heirarchicalEdges>
  <sequentialEdges>
  </sequentialEdges>
</data>
"""

DEPENDENCIES = """<?xml version="1.0"?>
<data>
  <behavior name="Explore">
    <dependency>ScanDone</dependency>
  </behavior>
</data>
"""

EXPLORE = '''"""Explore: counts the robots that finished scanning; sets Explored when all did."""
from BehaviorBase import BehaviorBase


class Explore(BehaviorBase):
    def __init__(self, robotName, behaviorName, params=()):
        super().__init__(robotName, behaviorName, params)
        self.done = set()

    def onReceive(self, key, value):
        if key == "ScanDone":
            self.done.add(value)
            self.log(f"{value} finished scanning ({len(self.done)} of {len(self.team)})")
            if set(self.team) <= self.done:
                self.update("Explored", "True")
'''

SCAN = '''"""Scan: a behaviour template. Replace the body of run() with your robot's work."""
from BehaviorBase import BehaviorBase


class Scan(BehaviorBase):
    def run(self):
        self.log("scanning")
        if self.sleep(2.0):                  # plan seconds; returns False once stopped
            self.update("ScanDone", self.robotName)

    def onTerminate(self):
        self.log("stopping the scanner")     # stop actuators here
'''

TEST = """<!-- The mission with {robots} robots under rostest: it must end with every robot halted. -->
<launch>
  <arg name="result" default="$(optenv ROS_HOME /tmp)/{name}-$(anon mission).result"/>
  <include file="$(find {name})/launch/team.launch">
    <arg name="time_scale" value="5"/>
  </include>
  <node name="mission" pkg="bite" type="bite_mission" output="screen"
        args="--robots {robots} --result $(arg result)"/>
  <test test-name="mission_halts" pkg="bite" type="mission_result.py" time-limit="240"
        args="$(arg result)"/>
</launch>
"""


def team_launch(name: str, robots: int) -> str:
    team = ",".join(f"robot{i}" for i in range(1, robots + 1))
    body = "".join(f"""  <include file="$(find bite)/launch/robot.launch">
    <arg name="package" value="{name}"/>
    <arg name="robot" value="robot{i}"/>
    <arg name="team" value="{team}"/>
    <arg name="time_scale" value="$(arg time_scale)"/>
  </include>
""" for i in range(1, robots + 1))
    return (f"<!-- {robots} robots running {name}'s plan; add robots by adding includes. -->\n"
            f"<launch>\n  <arg name=\"time_scale\" default=\"1\"/>\n{body}</launch>\n")


def _read(path: str) -> str:
    with open(path, encoding="utf-8") as handle:
        return handle.read()


def launcher_with(registry: Dict[str, str]) -> str:
    """bite's BehaviorLauncher.py with the registry replaced by the package's own."""
    text = _read(program("BehaviorLauncher.py"))
    table = "BEHAVIORS = {\n" + "".join(f'    "{k}": "{v}",\n' for k, v in registry.items()) + "}"
    return re.sub(r"BEHAVIORS = \{.*?\n\}", table, text, count=1, flags=re.S)


def create(name: str, where: str, robots: int) -> str:
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise ValueError(f"'{name}' is not a valid package name: use lower case letters, "
                         "digits and underscores, starting with a letter")
    root = os.path.join(where, name)
    if os.path.exists(root):
        raise FileExistsError(f"{root} already exists; choose another name or folder")
    files = {
        "package.xml": PACKAGE_XML.format(name=name),
        "CMakeLists.txt": CMAKE.format(name=name),
        "plan.xml": PLAN,
        "dependencies.xml": DEPENDENCIES,
        "src/explore.py": EXPLORE,
        "src/scan.py": SCAN,
        "src/BehaviorLauncher.py": launcher_with({"Explore": "explore:Explore",
                                                  "Scan": "scan:Scan"}),
        "launch/team.launch": team_launch(name, robots),
        "test/mission.test": TEST.format(name=name, robots=robots),
        "src/BehaviorBase.py": _read(program("BehaviorBase.py")),
    }
    for path, text in files.items():
        full = os.path.join(root, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "w", encoding="utf-8") as handle:
            handle.write(text)
    os.chmod(os.path.join(root, "src", "BehaviorLauncher.py"), 0o755)
    return root


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="bite_create_pkg", description=__doc__.split("\n")[0])
    parser.add_argument("name")
    parser.add_argument("dir", nargs="?", default=".")
    parser.add_argument("--robots", type=int, default=2, help="robots in launch/team.launch")
    args = parser.parse_args(argv)
    try:
        root = create(args.name, args.dir, args.robots)
    except (ValueError, FileExistsError, NotInstalled) as error:
        print(f"bite_create_pkg: {error}", file=sys.stderr)
        return 2
    print(f"created {root}: build it in your catkin workspace (catkin_make), then\n"
          f"  roslaunch {args.name} team.launch      # {args.robots} robots\n"
          f"  rostest {args.name} mission.test")
    return 0
