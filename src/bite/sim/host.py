"""The behaviour processes of the simulation: real BehaviorBase classes on a virtual clock.

The simulation runs the very classes a package registers in its BehaviorLauncher.py (the
sample's, or yours), not scripts written for it, so what a unit test shows of a mission
is what its behaviours do on ROS. A behaviour's `run()` is ordinary blocking code
(`while self.sleep(5): ...`); each runs in a greenlet of its own, and `sleep` hands
control back to the simulation until the virtual clock reaches the wake-up time. One
thing runs at a time, in an order the seed fixes, so a seeded run repeats exactly.

What each callback sees is what the ROS process gives it (bite.behavior): `__init__`
with the knowledge base ready, the versions queued for the entry before `run()`, each
version once and never two `onReceive` at a time, `onReceive('Team', ...)` with `team`
already new, `onTerminate` on the stop, and an exception in any of them is a crash (exit
code 1) unless the entry was stopped. `getParam` answers the simulation's parameters
(`/bite/seed`, `/bite/time_scale` and those it was given). Two differences: `onReceive`
runs at once in whatever is running when the version arrives, so a `sleep` inside it
returns at once; and virtual time only passes in `sleep`: `time.sleep` takes real time
and none of the simulation's, and a behaviour that waits on ROS itself (`rospy.sleep`,
a topic, a service: the original's style) blocks the simulation, so such a behaviour
runs on ROS only.
"""
from __future__ import annotations

import collections
import itertools
import logging
import os
import sys
import traceback
from typing import (Callable, Deque, Dict, Iterable, Iterator, List, Mapping, Optional,
                    Set, Tuple)

import greenlet

from bite.behaviorbase import ADOPTERS, BehaviorBase, is_news
from bite.behaviors.load import load, registered
from bite.behaviors.crashnote import CrashNote, summary
from bite.knowledge.facts import Fact
from bite.tools.ownfiles import program

_LOG = logging.getLogger("bite.sim")
SLEEPS_AFTER_STOP = 100   # a run() still sleeping after that many, stopped, is given up


def registry_of(launcher: str) -> Dict[str, str]:
    """The BEHAVIORS table of a BehaviorLauncher.py (name -> "module:Class"), read
    without running the file (it imports rospy)."""
    table = registered(launcher)
    if table is not None:
        return table
    raise ValueError(f"{launcher}: no BEHAVIORS = {{'Name': 'module:Class', ...}} table; "
                     "list your behaviours there as BehaviorLauncher.py does")


class BehaviorClasses(Mapping[str, type]):
    """A launcher's behaviours by name, each module imported when first asked for (as
    the launcher does, with the modules found next to it)."""

    def __init__(self, launcher: str) -> None:
        self.launcher = launcher
        self.table = registry_of(launcher)
        self._loaded: Dict[str, type] = {}

    def __getitem__(self, name: str) -> type:
        if name not in self._loaded:
            folder = os.path.dirname(os.path.realpath(self.launcher))
            if folder not in sys.path:
                sys.path.append(folder)
            cls = load(self.table, name, folder)
            if not (isinstance(cls, type) and issubclass(cls, BehaviorBase)):
                raise TypeError(f"{self.launcher}: {self.table[name]} is not a "
                                "BehaviorBase subclass")
            self._loaded[name] = cls
        return self._loaded[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self.table)

    def __len__(self) -> int:
        return len(self.table)


def sample_behaviors() -> BehaviorClasses:
    """The behaviours bite's own BehaviorLauncher.py registers (the sample mission's),
    from the source tree or the install space (bite.tools.ownfiles)."""
    return BehaviorClasses(program("BehaviorLauncher.py"))


class SimProcess:
    """One behaviour process of one robot: the behaviour object, its greenlet, and
    what the knowledge base gave it. The simulation calls spawn, deliver, stop and end;
    the behaviour calls the BehaviorHost methods."""

    def __init__(self, robot: str, entry: str, team: Tuple[str, ...], node: str,
                 name: str, params: str, cls: type, settings: Mapping[str, object],
                 read: Callable[[str], str], write: Callable[[str, str, List[str]], None],
                 at: Callable[[float, Callable[[], None]], None],
                 exited: Callable[[int], None]) -> None:
        self.robot, self.entry, self.team, self.node = robot, entry, team, node
        self.name, self.params, self.cls = name, params, cls
        # (as the ROS process reads /bite/time_scale)
        self.time_scale = float(settings.get("/bite/time_scale", 1.0) or 1.0)
        self.settings = settings
        self._read, self._write, self._at, self._exited = read, write, at, exited
        self.behavior: Optional[BehaviorBase] = None
        self.attached = False
        self.ended = False           # stopped, killed or crashed: nothing more reaches it
        self.crash: Optional[CrashNote] = None   # the exception it crashed with
        self._seen: Set[Tuple[str, int]] = set()
        self._inbox: Deque[Tuple[str, str, str]] = collections.deque()
        self._delivering = False
        self._glet: Optional[greenlet.greenlet] = None
        self._parked = False
        self._sleeping: Optional[int] = None
        self._tokens = itertools.count()
        self._sleeps_after_stop = 0

    # ------------------------------------------------------ the simulation's side
    def spawn(self, backlog: Iterable[Fact]) -> None:
        """The process is up: construct the behaviour, hand it the versions queued so
        far, then run() until it first sleeps or returns."""
        if self.ended:
            return
        self._glet = greenlet.greenlet(self._main)
        self._resume(list(backlog))

    def deliver(self, fact: Fact) -> None:
        """A version for this entry: onReceive once per version, never two at a time."""
        if self.ended or not self.attached or fact.ident in self._seen:
            return
        self._seen.add(fact.ident)
        self._inbox.append((fact.key, fact.value, fact.origin))
        if self._delivering:
            return                   # the onReceive running now takes it next
        self._delivering = True
        try:
            while self._inbox and not self.ended:
                self._receive(*self._inbox.popleft())
        finally:
            self._delivering = False

    def stop(self) -> None:
        """BITE stopped the entry: onTerminate, then run() sees the stop in sleep()."""
        if self.ended:
            return
        self.ended = True
        behavior = self.behavior
        if behavior is None:
            return                   # stopped before it was up
        behavior._stopped.set()
        try:
            behavior.onTerminate()
        except Exception:  # noqa: BLE001 - the process ends anyway
            _LOG.debug("%s %s: onTerminate raised\n%s", self.robot, self.name,
                       traceback.format_exc())
        if self._parked and self._sleeping is not None:
            self._resume()           # its sleep returns False: it may end by itself
        self._finish()

    def end(self) -> None:
        """The process dies with its robot: no onTerminate, no more callbacks."""
        self.ended = True
        if self.behavior is not None:
            self.behavior._stopped.set()
        self._finish()

    # ----------------------------------------------- the behaviour's host
    def get(self, key: str) -> str:
        return self._read(key)

    def update(self, key: str, value: str) -> None:
        self._write(key, value, [])

    def broadcast(self, key: str, value: str, to: List[str]) -> None:
        self._write(key, value, to)

    def sleep(self, behavior: BehaviorBase, seconds: float) -> bool:
        if greenlet.getcurrent() is not self._glet:
            return not behavior.isStopped()  # in onReceive: no virtual time passes there
        if behavior.isStopped():
            self._sleeps_after_stop += 1
            while self._sleeps_after_stop > SLEEPS_AFTER_STOP:
                self._park()         # a loop that ignores the stop: it is given up
            return False
        token = next(self._tokens)
        self._sleeping = token
        self._at(seconds / self.time_scale, lambda: self._wake(token))
        self._park()
        self._sleeping = None
        return not behavior.isStopped()

    def log(self, behavior: BehaviorBase, text: str) -> None:
        _LOG.debug("[%s %s] %s", behavior.robotName, behavior.behaviorName, text)

    def param(self, name: str, default: object) -> object:
        return self.settings.get(name, default)

    # ------------------------------------------------------------- inside
    def _adopt(self, behavior: BehaviorBase) -> None:
        behavior._adopted(self, self.entry, self.node, self.team)
        self.behavior = behavior

    def _main(self, backlog: List[Fact]) -> None:
        try:
            ADOPTERS.append(self._adopt)
            try:
                behavior = self.cls(self.robot, self.name, self.params)
            finally:
                ADOPTERS.remove(self._adopt)
            if self.behavior is not behavior:
                self._adopt(behavior)
            self.attached = True
            for fact in backlog:
                self.deliver(fact)
            if not behavior.isStopped():
                behavior.run()
        except greenlet.GreenletExit:
            raise
        except Exception:  # noqa: BLE001 - a crash is reported by exit code
            self._crash("run" if self.attached else "__init__")

    def _receive(self, key: str, value: str, origin: str) -> None:
        behavior = self.behavior
        assert behavior is not None
        if not is_news(behavior, key, value, origin):
            return
        try:
            behavior.onReceive(key, value)
        except Exception:  # noqa: BLE001 - a crash is reported by exit code
            self._crash("onReceive")

    def _crash(self, where: str) -> None:
        """The exception being handled ends the process, as on ROS: exit code 1 and the
        exception's note (bite.behaviors.crashnote) for the engine."""
        if self.ended or (self.behavior is not None and self.behavior.isStopped()):
            return
        _LOG.warning("%s %s crashed in %s()\n%s", self.robot, self.name, where,
                     traceback.format_exc())
        self.ended = True
        if self.behavior is not None:
            self.behavior._stopped.set()
        error = sys.exc_info()[1]
        self.crash = CrashNote(summary(error), f"{where}()") if error else None
        self._exited(1)
        if greenlet.getcurrent() is not self._glet:
            self._finish()

    def _wake(self, token: int) -> None:
        if self._sleeping == token and self._parked and not self.ended:
            self._resume()

    def _resume(self, *args: object) -> None:
        """Run the greenlet until it parks or ends, then come back here (whoever runs
        now: the simulation, or another behaviour whose update stopped this one)."""
        glet = self._glet
        if glet is None or glet.dead:
            return
        if glet and not self._parked:
            return                   # started and not waiting: it is running now, up
                                     # the chain of what called this
        glet.parent = greenlet.getcurrent()
        glet.switch(*args)

    def _park(self) -> None:
        glet = self._glet
        assert glet is not None and greenlet.getcurrent() is glet
        self._parked = True
        try:
            glet.parent.switch()
        finally:
            self._parked = False

    def _finish(self) -> None:
        """Throw the greenlet away if it waits: it is never resumed again."""
        glet = self._glet
        if glet is not None and not glet.dead and self._parked:
            glet.parent = greenlet.getcurrent()
            glet.throw(greenlet.GreenletExit)
