"""ALLOCATE and VOTE as ROS services named in plan.xml, called without blocking the engine.

Each call runs in its own thread and posts its answer back to the node's queue. A method
is looked up in the robot's namespace (`/robot1/allocate_half`), then where the original
BITE's service nodes advertise it (`/bite/robot1/allocate_half`). A service that is in
neither place is reported once, naming both, while the call keeps waiting up to a
deadline; then the engine gets an error instead of a silent hang. A call that never
reached the service (the master died between the lookup and the call, or the service
node was restarting) is looked up and asked again within the same deadline, so a robot
rides out a master restart instead of halting on a method error.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import rospy
from bite.srv import Allocate, Vote

from bite.team.messages import CallAllocate, CallVote
from bite.ros.names import original_name, robot_name


RETRY_PAUSE = 0.25   # s between lookups of a service whose master or node did not answer


# methods this node serves itself, by kind ("allocate", "vote") and name: each takes the
# nodes, the current team and the robot, as bite.protocols' do
Local = Dict[str, Dict[str, Callable[[Sequence[str], Sequence[str], str], object]]]


class MethodCaller:
    def __init__(self, robot: str, post: Callable[[Tuple], None], timeout: float,
                 local: Optional[Local] = None) -> None:
        self._robot = robot
        self._post = post
        self._timeout = timeout
        self._local: Local = local or {}
        self._proxies: Dict[str, rospy.ServiceProxy] = {}
        self._lock = threading.Lock()

    def call(self, action: object) -> None:
        assert isinstance(action, (CallAllocate, CallVote))
        method = self._local.get(_kind(action), {}).get(action.method)
        if method is not None:
            self._answer_here(method, action)
            return
        threading.Thread(target=self._run, args=(action,), daemon=True).start()
        # (a thread per call: calls are rare, and a slow service must not block the engine)

    def _answer_here(self, method: Callable, action: object) -> None:
        """A method this node serves itself, answered at once: bite.protocols' methods
        are pure and take microseconds. An error is posted as a service's would be."""
        assert isinstance(action, (CallAllocate, CallVote))
        try:
            got = method(action.nodes, action.team, self._robot)
        except Exception as error:   # as a service's handler error: the robot goes on
            self._post(("method_error", action.request,
                        f"{_kind(action)} method {action.method} (served by BITE.py) "
                        f"failed: {error}"))
            return
        self._post_answer(action, got.node, tuple(getattr(got, "team", ())), got.params)

    def _post_answer(self, action: object, node: str, team: Tuple[str, ...],
                     params: str) -> None:
        if isinstance(action, CallAllocate):
            self._post(("allocate", action.request, node, team, params))
        else:
            self._post(("vote", action.request, node, params))

    def _forget(self, name: str) -> None:
        with self._lock:
            proxy = self._proxies.pop(name, None)
        if proxy is not None:
            proxy.close()

    def places(self, method: str) -> List[str]:
        """Where `method` may be served, in the order they are tried."""
        here = rospy.resolve_name(robot_name(self._robot, method))
        original = original_name(self._robot, method)
        return [here] if here == original else [here, original]

    def _find(self, method: str, kind: str, deadline: float) -> str:
        """The name `method` is served at, looked up on the master until `deadline`
        (monotonic), saying once what is missing."""
        places = self.places(method)
        warned = False
        while True:
            for name in places:
                try:
                    rospy.wait_for_service(name, timeout=0.25)
                    return name
                except rospy.ROSException:
                    pass
            if time.monotonic() >= deadline:
                raise rospy.ROSException(f"no {kind} service at {' or '.join(places)} "
                                         f"after {self._timeout:g} s")
            if not warned:
                warned = True
                rospy.logwarn("bite: waiting for the %s service %s (up to %.0f s); start "
                              "Allocate.py/Vote.py or your own service node in this "
                              "robot's namespace", kind, " or ".join(places),
                              self._timeout)

    def _ask(self, method: str, kind: str, srv_type: type, action: object) -> object:
        """One answer. An open connection is used straight away: asking the master first
        costs two round trips through one busy process at the moment of every decision.
        A connection that broke (the service restarted) is looked up and opened again."""
        assert isinstance(action, (CallAllocate, CallVote))
        args = (list(action.nodes), list(action.team))
        with self._lock:
            proxy = self._proxies.get(method)
        if proxy is not None:
            try:
                return proxy(*args)
            except rospy.ServiceException:
                self._forget(method)
        deadline = time.monotonic() + self._timeout
        while True:
            name = self._find(method, kind, deadline)
            proxy = rospy.ServiceProxy(name, srv_type, persistent=True)
            try:
                answer = proxy(*args)
            except rospy.ServiceException as error:
                if not self._unreached(proxy, error) or time.monotonic() >= deadline:
                    raise
                time.sleep(RETRY_PAUSE)
                continue
            with self._lock:
                self._proxies[method] = proxy
            return answer

    @staticmethod
    def _unreached(proxy: rospy.ServiceProxy, error: Exception) -> bool:
        """Whether a failed first call never reached the service: a new proxy asks the
        master again where the service is, and the master may have died (or the service
        ended) since `_find` saw it. Such a call is asked again once the master answers.
        A service that answered with an error, or refused the connection itself (a
        wrong service type: "remote error reported"), is not asked again. A persistent
        proxy keeps its transport only once it has connected to the service."""
        return proxy.transport is None and "remote error" not in str(error)

    def _run(self, action: object) -> None:
        assert isinstance(action, (CallAllocate, CallVote))
        kind = _kind(action)
        srv_type = Allocate if isinstance(action, CallAllocate) else Vote
        name = " or ".join(self.places(action.method))
        try:
            answer = self._ask(action.method, kind, srv_type, action)
        except rospy.ROSInterruptException:
            return
        except (rospy.ROSException, rospy.ServiceException) as error:
            self._post(("method_error", action.request,
                        f"{kind} service {name} failed: {error}"))
            return
        self._post_answer(action, answer.node, tuple(getattr(answer, "newTeam", ())),
                          answer.params)


def _kind(action: object) -> str:
    return "allocate" if isinstance(action, CallAllocate) else "vote"
