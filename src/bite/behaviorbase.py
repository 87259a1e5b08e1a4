"""BehaviorBase, the class a BITE behaviour subclasses, apart from what runs it.

A behaviour talks to the world only through its framework methods, and those go to the
*host* that runs it: on ROS the behaviour process BITE.py started (bite.behavior: the
knowledge base's services, rospy's clock and log), in the simulation one simulated
process on the virtual clock (bite.sim.host). So the very classes a package registers in
its BehaviorLauncher.py run in both, and this module never imports rospy.

Lifecycle of one behaviour (BITE starts one per stack entry <node, team, params>):

====================  ===================  =============================================
callback              thread (ROS)         when
====================  ===================  =============================================
``__init__``          main                 first; the knowledge base is ready once
                                           ``BehaviorBase.__init__`` returns, so
                                           ``update``, ``getKnowledge`` and
                                           ``rospy.sleep`` work here (as in the original)
``onReceive(k, v)``   delivery thread      once per fact version this robot took in
                                           after the entry started (teammates' updates
                                           and this robot's own, repeats of a value
                                           included); never twice for one version, never
                                           two at a time; may run while ``run`` runs.
                                           Also ``onReceive('Team', 'a,b')`` when the
                                           entry's sub-team changes while it runs (a
                                           teammate declared failed, readmitted, or two
                                           parts merged); ``team`` is already the new one
``run()``             main                 once, after the versions made so far were
                                           delivered; return when done (the process then
                                           only listens, until it is stopped)
``onTerminate()``     terminate thread     once, when BITE stops the entry (or the
                                           robot's BITE node is gone): stop actuators here
====================  ===================  =============================================

Framework methods, callable from any callback: ``getKnowledge(key)`` (a string; ``'False'``
for an unknown key; ``'Team'`` is the entry's sub-team, comma-separated, as the original
gave it), ``update(key, value)``, ``broadcast(to, key, value)`` (an update that the listed
robots receive too, whether or not their behaviours depend on the key),
``sleep(seconds)`` (plan seconds, divided by the global parameter ``/bite/time_scale``;
returns False at once when the entry is stopped; ``rospy.sleep`` works too on ROS, but a
stop then ends the process up to a second later, and the simulation cannot see it),
``isStopped()``, ``log(text)``, ``getParam(name, default)`` (a global parameter such as
``/bite/seed``: the ROS parameter, or the simulation's). Attributes: ``robotName``,
``behaviorName``, ``params`` (list of strings from the allocation), ``team`` (the entry's
sub-team), ``node`` (the plan node), ``entry`` (the stack entry's identity). What happens
after ``onTerminate`` is the host's: bite.behavior says it for ROS.
"""
from __future__ import annotations

import logging
import threading
from typing import Callable, List, Optional, Protocol, Sequence, Union

from bite.knowledge.facts import TEAM_KEY, TEAM_ORIGIN

_LOG = logging.getLogger("bite.behavior")


class BehaviorHost(Protocol):
    """What runs a behaviour: where its framework methods go."""

    def get(self, key: str) -> str: ...

    def update(self, key: str, value: str) -> None: ...

    def broadcast(self, key: str, value: str, to: List[str]) -> None: ...

    def sleep(self, behavior: "BehaviorBase", seconds: float) -> bool: ...

    def log(self, behavior: "BehaviorBase", text: str) -> None: ...

    def param(self, name: str, default: object) -> object: ...


# The host of the behaviour being constructed: a host pushes its adopt() before it
# constructs the user's class, so that the class's own __init__ may already use the
# framework methods (the original's behaviours read knowledge in __init__).
ADOPTERS: List[Callable[["BehaviorBase"], None]] = []


class BehaviorBase:
    """Subclass me; override run(), onReceive() and/or onTerminate()."""

    def __init__(self, robotName: str, behaviorName: str,
                 params: Union[Sequence[str], str] = ()) -> None:
        self.robotName = robotName
        self.behaviorName = behaviorName
        if isinstance(params, str):
            params = [p.strip() for p in params.split(",") if p.strip()]
        self.params: List[str] = list(params)
        self.team: List[str] = [robotName]
        self.node = ""
        self.entry = ""
        self._stopped = threading.Event()
        self._host: Optional[BehaviorHost] = None
        if ADOPTERS:       # made by its host: connected, and given its entry
            ADOPTERS[-1](self)

    # ------------------------------------------------------ user callbacks
    def run(self) -> None:
        """The behaviour's main work (main thread). The default does nothing."""

    def onReceive(self, key: str, value: str) -> None:
        """A fact version arrived (delivery thread). The default ignores it."""

    def onTerminate(self) -> None:
        """The entry was stopped (terminate thread): stop what the behaviour drives."""

    # --------------------------------------------------- framework methods
    def getKnowledge(self, key: str) -> str:
        """The robot's current belief about `key`, as a string ('False' when unknown);
        `Team` is this entry's sub-team, comma-separated (the original's key)."""
        if key == TEAM_KEY:
            return ",".join(self.team)
        return str(self._hosted("getKnowledge").get(key))

    def update(self, key: str, value: object) -> None:
        """Tell the robot's knowledge base key := value (a new version, even if equal)."""
        self._hosted("update").update(str(key), str(value))

    def broadcast(self, to: Sequence[str], key: str, value: object) -> None:
        """The original's INFORM to listed robots: an update (as `update`) that the
        robots in `to` receive as well, even where no behaviour depends on the key;
        the teammates that do depend on it receive it anyway."""
        self._hosted("broadcast").broadcast(str(key), str(value), [str(r) for r in to])

    def sleep(self, seconds: float) -> bool:
        """Wait `seconds` plan seconds; False (at once) if the entry is stopped."""
        return self._hosted("sleep").sleep(self, max(0.0, float(seconds)))

    def isStopped(self) -> bool:
        return self._stopped.is_set()

    def log(self, text: str) -> None:
        if self._host is None:
            _LOG.info("[%s %s] %s", self.robotName, self.behaviorName, text)
        else:
            self._host.log(self, text)

    def getParam(self, name: str, default: object = None) -> object:
        """A global parameter (`/bite/seed`, `/bite/time_scale`, one of your own)."""
        return self._hosted("getParam").param(name, default)

    def _adopted(self, host: BehaviorHost, entry: str, node: str,
                 team: Sequence[str]) -> None:
        """What a host gives the behaviour it runs: its entry, and itself."""
        self.entry, self.node = entry, node
        self.team = list(team) or [self.robotName]
        self._host = host

    def _hosted(self, what: str) -> BehaviorHost:
        if self._host is None:
            raise RuntimeError(f"{type(self).__name__}.{what}() needs the process BITE "
                               "started (BehaviorLauncher.py) or the simulation")
        return self._host


def is_news(behavior: BehaviorBase, key: str, value: str, origin: str) -> bool:
    """Whether a delivered version goes to `behavior.onReceive`. A change of the entry's
    sub-team (the knowledge base's `Team` version, of no robot's origin) updates
    `behavior.team` first, so onReceive('Team', ...) sees the new one; the team it
    started with, or already had, is no news. Both hosts apply this rule."""
    if origin == TEAM_ORIGIN and key == TEAM_KEY:
        team = [t for t in value.split(",") if t]
        if not team or team == behavior.team:
            return False
        behavior.team = team
    return True
