"""The standard allocation and vote services of one robot, from `bite.protocols`.

Allocate.py and Vote.py serve one kind each, as the original's nodes did; StandardMethods.py
serves both from one process; a robot's launch has BITE.py serve both itself
(`serve_in_main_node`), which answers its own calls without a round trip.

Each robot serves them in its own namespace (`/robot1/allocate_half`), so BITE.py finds
the method named in plan.xml next to it and the answer is for that robot. The node ends
by itself a little after its robot halted, so a whole launch can end on its own.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Callable, Dict, List, Tuple

import rospy
from std_msgs.msg import String
from bite.srv import Allocate, AllocateResponse, Vote, VoteResponse

from bite import protocols
from bite.ros.nodes.methods import Local
from bite.ros.names import robot_name
from bite.ros.link.reregister import keep_registered
from bite.ros.process.rosout import cache_rosout_setting
from bite.ros.link.sockets import tune_this_process

LINGER = 3.0


def _robot_name(argv: List[str]) -> str:
    if argv:
        return argv[0]
    robot = rospy.get_param("~robot", "")
    return str(robot) or rospy.get_namespace().strip("/").split("/")[-1]


def _serve_until_halt(robot: str) -> int:
    """Serve until the robot's BITE node says it halted (its latched bite/halted; the
    status topic would wake this node at every transition for nothing)."""
    halted = threading.Event()
    rospy.Subscriber(robot_name(robot, "bite/halted"), String, lambda _msg: halted.set())
    while not rospy.is_shutdown() and not halted.wait(0.5):
        pass
    if not rospy.is_shutdown():
        rospy.sleep(LINGER)
    return 0


@dataclass(frozen=True)
class _Kind:
    """One kind of standard method: its service type, the methods by name, and how a
    method's result becomes that service's response."""
    srv_type: type
    methods: Dict[str, Callable]
    answer: Callable[[object], object]


ALLOCATIONS = _Kind(Allocate, protocols.ALLOCATE_METHODS,
                    lambda got: AllocateResponse(node=got.node, newTeam=list(got.team),
                                                 params=got.params))
VOTES = _Kind(Vote, protocols.VOTE_METHODS,
              lambda got: VoteResponse(node=got.node, params=got.params))


def _advertise(robot: str, kinds: List[_Kind]) -> List[rospy.Service]:
    """Each method of each kind as a service of that kind's type, named after it."""

    def handler(fn: Callable, answer: Callable[[object], object]) -> Callable:
        def handle(req: object) -> object:
            try:
                return answer(fn(req.nodes, req.currentTeam, robot))
            except protocols.ProtocolError as error:
                raise rospy.ServiceException(str(error)) from None
        return handle

    # in the robot's namespace, or (launched in the root namespace, as the original's
    # launch files do) at the original's /bite/<robot>/<method>
    services = [rospy.Service(robot_name(robot, name), kind.srv_type,
                              handler(fn, kind.answer))
                for kind in kinds for name, fn in kind.methods.items()]
    rospy.loginfo("bite: %s serves %s", robot, sorted(s.resolved_name for s in services))
    return services


def _serve(argv: List[str], node: str, kinds: List[_Kind]) -> int:
    """A node of its own that serves the methods of `kinds` until its robot halted."""
    tune_this_process()     # (bite.ros.link.sockets)
    rospy.init_node(node)
    cache_rosout_setting()
    robot = _robot_name(rospy.myargv(argv)[1:])
    _advertise(robot, kinds)
    keep_registered()
    return _serve_until_halt(robot)


def serve_in_main_node(robot: str) -> Tuple[List[rospy.Service], Local]:
    """The standard methods served by BITE.py itself (robot.launch, `services:=true`):
    the same services under the same names as StandardMethods.py's, for anyone who calls
    them, and the methods by kind (`allocate`, `vote`) for BITE.py to answer its own
    calls without a service round trip. One rospy process less per robot: a process holds
    about 19 MiB before any work, and this one served a few calls per decision."""
    services = _advertise(robot, [ALLOCATIONS, VOTES])
    return services, {"allocate": dict(ALLOCATIONS.methods), "vote": dict(VOTES.methods)}


def serve_allocations(argv: List[str]) -> int:
    """Allocate.py: the standard allocation methods, as the original's node."""
    return _serve(argv, "allocate", [ALLOCATIONS])


def serve_votes(argv: List[str]) -> int:
    """Vote.py: the standard vote methods, as the original's node."""
    return _serve(argv, "vote", [VOTES])


def serve_standard_methods(argv: List[str]) -> int:
    """StandardMethods.py: both kinds in one process, the same services under the same
    names. A robot's launch starts this one instead of Allocate.py and Vote.py: a rospy
    process holds about 20 MiB before any work, and the two serve a few calls per
    decision between them."""
    return _serve(argv, "standard_methods", [ALLOCATIONS, VOTES])
