"""ALLOCATE and VOTE as ROS services named in plan.xml, called without blocking the engine.

Each call runs in its own thread and posts its answer back to the node's queue. A service
that is not there is reported once, by its resolved name, while the call keeps waiting up
to a deadline; then the engine gets an error instead of a silent hang.
"""
from __future__ import annotations

import threading
from typing import Callable, Dict, Tuple

import rospy
from bite.srv import Allocate, Vote

from bite.messages import CallAllocate, CallVote


class MethodCaller:
    def __init__(self, post: Callable[[Tuple], None], timeout: float) -> None:
        self._post = post
        self._timeout = timeout
        self._proxies: Dict[str, rospy.ServiceProxy] = {}
        self._lock = threading.Lock()

    def call(self, action: object) -> None:
        threading.Thread(target=self._run, args=(action,), daemon=True).start()
        # (a thread per call: calls are rare, and a slow service must not block the engine)

    def _proxy(self, name: str, srv_type: type) -> rospy.ServiceProxy:
        with self._lock:
            proxy = self._proxies.get(name)
            if proxy is None:
                # persistent: a decision must not pay a TCP connection set-up per call
                proxy = rospy.ServiceProxy(name, srv_type, persistent=True)
                self._proxies[name] = proxy
            return proxy

    def _forget(self, name: str) -> None:
        with self._lock:
            proxy = self._proxies.pop(name, None)
        if proxy is not None:
            proxy.close()

    def _wait(self, name: str, kind: str) -> None:
        """Look the service up on the master, saying once what is missing."""
        try:
            rospy.wait_for_service(name, timeout=1.0)
        except rospy.ROSException:
            rospy.logwarn("bite: waiting for the %s service %s (up to %.0f s); start "
                          "Allocate.py/Vote.py or your own service node in this robot's "
                          "namespace", kind, name, self._timeout)
            rospy.wait_for_service(name, timeout=max(0.1, self._timeout - 1.0))

    def _ask(self, name: str, kind: str, srv_type: type, action: object) -> object:
        """One answer. An open connection is used straight away: asking the master first
        costs two round trips through one busy process at the moment of every decision.
        A connection that broke (the service restarted) is looked up and opened again."""
        assert isinstance(action, (CallAllocate, CallVote))
        args = (list(action.nodes), list(action.team))
        with self._lock:
            proxy = self._proxies.get(name)
        if proxy is not None:
            try:
                return proxy(*args)
            except rospy.ServiceException:
                self._forget(name)
        self._wait(name, kind)
        return self._proxy(name, srv_type)(*args)

    def _run(self, action: object) -> None:
        kind = "allocate" if isinstance(action, CallAllocate) else "vote"
        srv_type = Allocate if isinstance(action, CallAllocate) else Vote
        assert isinstance(action, (CallAllocate, CallVote))
        name = rospy.resolve_name(action.method)
        try:
            answer = self._ask(name, kind, srv_type, action)
        except rospy.ROSInterruptException:
            return
        except (rospy.ROSException, rospy.ServiceException) as error:
            self._post(("method_error", action.request,
                        f"{kind} service {name} failed: {error}"))
            return
        if isinstance(action, CallAllocate):
            self._post(("allocate", action.request, answer.node, tuple(answer.newTeam),
                        answer.params))
        else:
            self._post(("vote", action.request, answer.node, answer.params))
