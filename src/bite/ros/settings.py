"""Node settings: the original command-line arguments, else private parameters.

`BITE.py <package> <robot> <m1,...,mN>` and `KnowledgeBase.py <package> <robot>` keep
working as in the original; launch files may instead set `~package`, `~robot`, `~team`.
Team-wide knobs are read from the private parameter, then `/bite/<name>`, then a default.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import rospkg
import rospy

from bite.team.auth import KeyFileError, load_key_file
from bite.team.roster import Address, RosterError, read_roster
from bite.engine import EngineConfig
from bite.knowledge.facts import FusePolicy, make_policy
from bite.plan.model import package_plan_paths


class SettingsError(Exception):
    """A setting is missing or wrong; the message says what to do."""


def default_heartbeat(failure_timeout: float, transport: str = "topic") -> float:
    """The heartbeat period unless one is set. Over the team topic a quarter of the
    failure timeout (0.5 s at the default 2 s): TCP loses no heartbeat, it is only late. A
    large team on a loaded machine is given a longer timeout, and then hears each teammate
    as often as that needs: every heartbeat is read by every teammate's main node, so 32
    robots at 2 a second took 2,000 receptions a second, most of two cores, to say
    nothing new. Over UDP a tenth (0.2 s, the engine's own default, which the simulation
    runs on its lossy network): a datagram is lost, not late, and a teammate is declared
    failed only when every heartbeat of a failure timeout was lost (at 30 % loss 0.3^10,
    where four a timeout would be 0.3^4, about once a minute per pair)."""
    return failure_timeout / (10 if transport == "udp" else 4)


# The engine's defaults, but for two: ROS topics are TCP, so a heartbeat is late, never
# lost, and the period only sets how much later than failure_timeout a dead robot is
# noticed (bite.sim.simulation runs the engine's 0.2 s because its network drops messages; here it is
# default_heartbeat's quarter of the failure timeout); and robots of a launch come up over
# tens of seconds on a loaded machine.
ROS_ENGINE = EngineConfig(heartbeat_period=default_heartbeat(EngineConfig.failure_timeout),
                          startup_grace=30.0)


@dataclass(frozen=True)
class RobotSettings:
    package: str
    package_dir: str
    robot: str
    team: Tuple[str, ...]
    team_topic: str
    heartbeat_period: float
    retry_period: float
    failure_timeout: float
    startup_grace: float
    grace: float
    max_restarts: int
    on_gave_up: str
    method_timeout: float
    fuse: str
    ranking: Tuple[str, ...]
    key: Optional[bytes]
    behavior_output: str
    prestart: int
    plan_file: str
    dependencies_file: str
    master_timeout: float = 30.0
    wait_for_listeners: int = 0
    # robot.launch (services:=true) has BITE.py serve the standard methods itself
    serve_standard_methods: bool = False
    # robot.launch (knowledge:=true) has BITE.py keep the knowledge base in its process
    serve_knowledge: bool = False
    # /bite's parameters as read at start (Parameters), which BITE.py tells a new master
    team_parameters: Mapping[str, object] = field(default_factory=dict, compare=False)
    # the team channel: "topic" (the team topic) or "udp" (bite.ros.link.udp), the port
    # the main node listens on over UDP (0: any, announced on the master), and the
    # roster of every robot's address for teams with a master per robot
    transport: str = "topic"
    udp_port: int = 0
    roster: Optional[Mapping[str, Address]] = field(default=None, compare=False)

    def engine_config(self) -> EngineConfig:
        """The engine's timing as set (checked by read_settings), ROS_ENGINE otherwise."""
        return replace(ROS_ENGINE, heartbeat_period=self.heartbeat_period,
                       retry_period=self.retry_period, failure_timeout=self.failure_timeout,
                       startup_grace=self.startup_grace, max_restarts=self.max_restarts,
                       on_gave_up=self.on_gave_up)

    def policy(self) -> FusePolicy:
        """A fresh FUSE policy as set (checked by read_settings): the main node's engine
        and the knowledge base each take one, so both believe alike."""
        return make_policy(self.fuse, self.ranking)


def _tree(name: str) -> Dict[str, object]:
    """The parameters under namespace `name` (none when it holds none)."""
    try:
        value = rospy.get_param(name)
    except KeyError:
        return {}
    return dict(value) if isinstance(value, dict) else {}


class Parameters:
    """A node's settings: ~name, else /bite/name, else the default. Both namespaces are
    read from the master in two questions when the node starts, not two per setting:
    a question is a TCP connection of its own, and across a lossy link (or to a master
    that 32 robots are starting against) each one can take a second or more, so the
    forty-odd questions of one at a time held a robot's start for half a minute."""

    def __init__(self, private: Mapping[str, object], shared: Mapping[str, object]) -> None:
        self.private = dict(private)
        self.shared = dict(shared)

    @classmethod
    def fetch(cls) -> "Parameters":
        return cls(_tree(rospy.get_name()), _tree("/bite"))

    def __call__(self, name: str, default: object) -> object:
        if name in self.private:
            return self.private[name]
        return self.shared.get(name, default)


def _flag(value: object) -> bool:
    """A boolean parameter, also as launch files' text ("true", "1")."""
    if isinstance(value, str):
        return value.strip().lower() in ("true", "1", "yes")
    return bool(value)


def _team(text: object) -> Tuple[str, ...]:
    if isinstance(text, (list, tuple)):
        items = [str(t) for t in text]
    else:
        items = str(text).replace(" ", ",").split(",")
    return tuple(sorted({t.strip() for t in items if t.strip()}))


def _team_key(param: Parameters, node: str) -> Optional[bytes]:
    """The team key from ~team_key_file (a file only its owner may read) or ~team_key."""
    key_text = str(param("team_key", ""))
    key_file = str(param("team_key_file", ""))
    try:
        if key_file:
            return load_key_file(os.path.expanduser(key_file))
    except KeyFileError as error:
        raise SettingsError(f"{node}: {error}") from None
    return key_text.encode("utf-8") if key_text else None


def _fuse(param: Parameters, node: str) -> Tuple[str, Tuple[str, ...]]:
    """The FUSE policy's name and ranking, checked."""
    fuse = str(param("fuse", "latest"))
    ranking = tuple(r for r in str(param("ranking", "")).replace(" ", ",").split(",") if r)
    try:
        make_policy(fuse, ranking)
    except ValueError as error:
        raise SettingsError(f"{node}: parameter fuse: {error}") from None
    return fuse, ranking


TRANSPORTS = ("topic", "udp")


def _transport(param: Parameters, node: str, robot: str, team: Tuple[str, ...]
               ) -> Tuple[str, int, Optional[Dict[str, Address]]]:
    """The team channel's transport, the UDP port and the roster, checked."""
    transport = str(param("transport", "topic")).strip().lower()
    if transport not in TRANSPORTS:
        raise SettingsError(f"{node}: parameter transport is '{transport}'; set it to "
                            "'topic' (the team topic) or 'udp' (datagrams)")
    try:
        port = int(param("udp_port", 0))
    except (TypeError, ValueError):
        raise SettingsError(f"{node}: parameter udp_port is not a port number") from None
    path = str(param("roster", "")).strip()
    if not path:
        return transport, port, None
    if transport != "udp":
        raise SettingsError(f"{node}: a roster ({path}) names UDP addresses; set "
                            "transport to 'udp' as well")
    try:
        roster = read_roster(os.path.expanduser(path), team)
    except RosterError as error:
        raise SettingsError(f"{node}: {error}") from None
    if robot not in roster:
        raise SettingsError(f"{node}: {path}: no line for this robot, '{robot}'; add "
                            f"'{robot}: host:port'")
    return transport, roster[robot][1], roster


def read_settings(argv: Sequence[str], node: str, need_team: bool,
                  param: Optional[Parameters] = None) -> RobotSettings:
    """The settings from the arguments and `param` (the node's Parameters unless given)."""
    param = param or Parameters.fetch()
    args: List[str] = list(argv)
    usage = (f"usage: {node} <package> <robot>" + (" <member1,...,memberN>" if need_team
                                                   else " [<member1,...,memberN>]") +
             " (or set the private parameters ~package, ~robot" +
             (", ~team" if need_team else "") + ")")
    package = args[0] if len(args) > 0 else str(param("package", ""))
    robot = args[1] if len(args) > 1 else str(param("robot", ""))
    team = _team(args[2]) if len(args) > 2 else _team(param("team", ""))
    if not package or not robot:
        raise SettingsError(usage)
    if need_team and not team:
        raise SettingsError(usage)
    if need_team and robot not in team:
        raise SettingsError(f"{node}: robot '{robot}' is not in the team {list(team)}; "
                            "list every member, this robot included")
    if not team:
        team = (robot,)
    try:
        package_dir = rospkg.RosPack().get_path(package)
    except rospkg.ResourceNotFound:
        raise SettingsError(f"{node}: package '{package}' not found; source the workspace "
                            "that contains it (source devel/setup.bash)") from None
    key = _team_key(param, node)
    transport, udp_port, roster = _transport(param, node, robot, team)
    fuse, ranking = _fuse(param, node)
    timing = {name: float(param(name, getattr(ROS_ENGINE, name))) for name in
              ("retry_period", "failure_timeout", "startup_grace")}
    timing["heartbeat_period"] = float(param("heartbeat_period", default_heartbeat(
        timing["failure_timeout"], transport)))
    settings = RobotSettings(
        package=package, package_dir=package_dir, robot=robot, team=team,
        team_topic=str(param("team_topic", "/bite/team")),
        grace=float(param("stop_grace", 2.0)),
        max_restarts=int(param("max_restarts", ROS_ENGINE.max_restarts)),
        on_gave_up=str(param("on_gave_up", ROS_ENGINE.on_gave_up)),
        **timing,
        method_timeout=float(param("method_timeout", 30.0)),
        fuse=fuse,
        ranking=ranking,
        key=key,
        behavior_output=str(param("behavior_output", "log")),
        prestart=int(param("prestart", 0)),
        plan_file=str(param("plan_file", "")),
        dependencies_file=str(param("dependencies_file", "")),
        master_timeout=float(param("master_timeout", 30.0)),
        wait_for_listeners=int(param("wait_for_listeners", 0)),
        serve_standard_methods=_flag(param("serve_standard_methods", False)),
        serve_knowledge=_flag(param("serve_knowledge", False)),
        team_parameters=param.shared,
        transport=transport, udp_port=udp_port, roster=roster)
    try:
        settings.engine_config()
    except ValueError as error:
        raise SettingsError(f"{node}: parameters (~name or /bite/name): {error}") from None
    return settings


def plan_paths(settings: RobotSettings) -> Tuple[str, Optional[str]]:
    """plan.xml and dependencies.xml: the package's, unless ~plan_file names others."""
    if settings.plan_file:
        return settings.plan_file, settings.dependencies_file or None
    plan, deps = package_plan_paths(settings.package_dir)
    return plan, settings.dependencies_file or deps
