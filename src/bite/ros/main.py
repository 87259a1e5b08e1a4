"""Start-up of the node entry scripts: settings, plan validation, one clear error."""
from __future__ import annotations

import sys
from typing import Callable, List

import rospy

from bite.plan.model import PlanError, load_plan
from bite.ros.process.rosout import cache_rosout_setting
from bite.ros.link.sockets import tune_this_process
from bite.ros.settings import RobotSettings, SettingsError, plan_paths, read_settings


def _fail(message: str, code: int) -> int:
    """One clear message (stderr and rosout), and the exit code: never a traceback."""
    print(message, file=sys.stderr, flush=True)
    if rospy.core.is_initialized():
        rospy.logfatal(message.splitlines()[0] if message else "failed")
    return code


def run_robot_node(argv: List[str], script: str, default_name: str, need_team: bool,
                   build: Callable[[RobotSettings, object], object]) -> int:
    tune_this_process()     # the team's connections and the master's (bite.ros.link.sockets)
    rospy.init_node(default_name)
    cache_rosout_setting()
    try:
        settings = read_settings(rospy.myargv(argv)[1:], script, need_team)
        plan_file, deps_file = plan_paths(settings)
        plan = load_plan(plan_file, deps_file)
        node = build(settings, plan)
    except SettingsError as error:
        return _fail(str(error), 2)
    except PlanError as error:
        return _fail(f"{script}: the plan has errors; nothing was started:\n{error}", 1)
    except Exception as error:  # noqa: BLE001 - the launcher check raises its own kind
        from roslaunch.core import RLException

        from bite.ros.nodes.bite_node import LauncherError
        if isinstance(error, (LauncherError, RLException)):
            return _fail(f"{script}: {error}", 1)
        raise
    return int(node.run())
