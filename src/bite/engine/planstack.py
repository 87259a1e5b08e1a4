"""One robot's stack of plan entries and the behaviours that run them: the PlanStack.

It owns the stack (bottom first), which entries have a running behaviour and since
when, how often each behaviour was started again, and the plan's questions (children,
followers, preconditions, termination conditions). It starts and stops behaviours itself
(StartEntry, StopEntry and their events, into the engine's Outbox), because nothing else
may: so a behaviour runs exactly while its entry is on the stack and the robot has
settled. What to push, pop or cut is the coordinator's decision; the stack answers
questions about itself (which entry terminated, which index an entry has) and the
behaviour-exit policy (ExitVerdict).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from bite.team import causes
from bite.behaviors.crashnote import CrashNote
from bite.engine.config import EngineConfig
from bite.engine.outbox import Outbox
from bite.team.messages import Entry, Halt, StartEntry, StopEntry
from bite.plan.model import Plan
from bite.team.stackinfo import StackItem
from bite.team.eventkinds import FAILURE, START, STOP

Holds = Callable[[str], bool]

RETURNED = "returned"    # run() returned with 0: the entry stays until it terminates
RESTART = "restart"      # crashed: start it again
GAVE_UP = "gave_up"      # crashed once more than max_restarts allows


@dataclass(frozen=True)
class ExitVerdict:
    """What a behaviour's own exit means: RETURNED, RESTART (the `tries`-th) or GAVE_UP
    (after `tries` restarts)."""

    what: str
    entry: Entry
    behavior: str
    tries: int = 0


def root_chain(plan: Plan) -> Tuple[str, ...]:
    """The nodes the bottom of the stack can hold: the root and, in order, whatever its
    sequential edges lead to. A merge at the root chooses among them."""
    chain = [plan.root]
    for node in chain:
        chain += [f for f in plan.followers.get(node, ()) if f not in chain]
    return tuple(chain)


class PlanStack:
    """The stack of one robot, its running behaviours, and the plan's questions."""

    def __init__(self, plan: Plan, out: Outbox) -> None:
        self.plan = plan
        self.out = out
        self.entries: List[Entry] = []
        self.running: Dict[str, Entry] = {}
        self.condition_keys = plan.condition_keys()
        self.root_chain = root_chain(plan)
        self._started: Dict[str, float] = {}
        self._restarts: Dict[str, int] = {}

    # ------------------------------------------------------------ the plan
    def children(self, node: str) -> Tuple[str, ...]:
        return tuple(self.plan.children.get(node, ()))

    def followers(self, node: str) -> Tuple[str, ...]:
        return tuple(self.plan.followers.get(node, ()))

    def behavior(self, node: str) -> str:
        return self.plan.node(node).behavior

    def qualifying(self, options: Sequence[str], holds: Holds) -> Tuple[str, ...]:
        """The options whose preconditions all hold (TEST, lines 7, 11, 34, 38)."""
        return tuple(n for n in options
                     if all(holds(c) for c in self.plan.node(n).preconds))

    def ends(self, node: str, holds: Holds) -> bool:
        """Whether `node`'s termination conditions all hold (it has some) by `holds`."""
        conds = self.plan.node(node).termconds
        return bool(conds) and all(holds(c) for c in conds)

    # ------------------------------------------------------------ the stack
    def top(self) -> Optional[Entry]:
        return self.entries[-1] if self.entries else None

    def index_of(self, ident: str) -> Optional[int]:
        return next((i for i, e in enumerate(self.entries) if e.ident == ident), None)

    def push(self, entry: Entry) -> None:
        self.entries.append(entry)

    def terminated(self, holds: Holds) -> Optional[int]:
        """The index of the bottom-most entry whose termination conditions hold."""
        return next((i for i, e in enumerate(self.entries) if self.ends(e.node, holds)),
                    None)

    def pop_from(self, index: int, reason: str) -> None:
        """Stop (top down) and pop `self.entries[index]` and everything above it."""
        for entry in reversed(self.entries[index:]):
            if entry.ident in self.running:
                self.stop(entry, reason)
        del self.entries[index:]

    def cut_above(self, index: int, reason: str) -> None:
        """Stop and pop every entry above `self.entries[index]`."""
        self.pop_from(index + 1, reason)

    def set_team(self, index: int, team: Tuple[str, ...]) -> Entry:
        """`self.entries[index]` goes on with `team` (running or not)."""
        kept = replace(self.entries[index], team=team)
        self.entries[index] = kept
        if kept.ident in self.running:
            self.running[kept.ident] = kept
        return kept

    def adopt(self, items: Sequence[StackItem]) -> None:
        """The entries of a teammate's heartbeat (a restarted robot taken back: their
        params, its own, are lost)."""
        self.entries = [Entry(item.ident, item.node, item.team) for item in items]

    def described(self) -> Tuple[str, ...]:
        """The running entries as the heartbeat tells them (bite.team.stackinfo)."""
        return tuple(StackItem(e.node, e.ident, e.team, self._started.get(e.ident, 0.0))
                     .format() for e in self.entries if e.ident in self.running)

    # ------------------------------------------------------------ behaviours
    def settle(self, now: float) -> None:
        """Lines 14-18: stop what left the stack, start what is new."""
        on_stack = {e.ident for e in self.entries}
        for ident in [i for i in self.running if i not in on_stack]:
            self.stop(self.running[ident], "no longer on the stack")
        for entry in self.entries:
            if entry.ident not in self.running:
                self.running[entry.ident] = entry
                self._started[entry.ident] = now
                self.out.put(StartEntry(entry, self.behavior(entry.node)))
                self.out.event(START, entry)

    def stop(self, entry: Entry, reason: str) -> None:
        if self.running.pop(entry.ident, None) is None:
            return
        self._started.pop(entry.ident, None)
        self.out.put(StopEntry(entry, self.behavior(entry.node), reason))
        self.out.event(STOP, entry, reason)

    def stop_all(self, reason: str) -> None:
        """Stop every running behaviour (in the order they started) and empty the stack."""
        for entry in list(self.running.values()):
            self.stop(entry, reason)
        self.entries.clear()

    def exit_verdict(self, entry_id: str, code: int, max_restarts: int
                     ) -> Optional[ExitVerdict]:
        """What the exit of the behaviour of `entry_id` with `code` means (None: the
        entry no longer runs): a return is no failure; a crash is started again
        `max_restarts` times, then given up."""
        entry = self.running.get(entry_id)
        if entry is None:
            return None
        behavior = self.behavior(entry.node)
        if code == 0:
            return ExitVerdict(RETURNED, entry, behavior)
        tries = self._restarts.get(entry_id, 0)
        if tries < max_restarts:
            self._restarts[entry_id] = tries + 1
            return ExitVerdict(RESTART, entry, behavior, tries + 1)
        return ExitVerdict(GAVE_UP, entry, behavior, tries)

    def exited(self, entry_id: str, code: int, crash: Optional[CrashNote],
               config: EngineConfig) -> Optional[Halt]:
        """A behaviour process ended by itself: report it (with the exception it crashed
        with, when it left one) and start it again per policy; the Halt to carry out when
        it gave up and the robot halts for it (config.on_gave_up)."""
        verdict = self.exit_verdict(entry_id, code, config.max_restarts)
        if verdict is None:
            return None
        entry, behavior, tries = verdict.entry, verdict.behavior, verdict.tries
        if verdict.what == RETURNED:
            self.out.event(FAILURE, entry, "behaviour returned by itself; the entry stays "
                           "on the stack until its termination conditions hold",
                           causes.BEHAVIOUR_RETURNED)
            return None
        error = crash.error if crash else ""
        crashed = (f"behaviour {behavior} crashed{crash.place() if crash else ''} "
                   f"(exit {code})" + (f": {error}" if error else ""))
        log = f" (log: {crash.log})" if crash and crash.log else ""
        if verdict.what == RESTART:
            self.out.event(FAILURE, entry, f"{crashed}; restart {tries} of "
                           f"{config.max_restarts}{log}", causes.BEHAVIOUR_CRASHED,
                           error=error)
            self.out.put(StartEntry(entry, behavior))
            return None
        halts = config.on_gave_up == "halt"
        self.out.event(FAILURE, entry, f"{crashed}; gave up after {tries} restarts"
                       f"{' (the robot halts)' if halts else ''}{log}",
                       causes.BEHAVIOUR_GAVE_UP, error=error)
        if not halts:
            return None
        return Halt(False, f"behaviour {behavior} of '{entry.node}' gave up after {tries} "
                    "restarts" + (f": {error}" if error else "") + log,
                    causes.BEHAVIOUR_GAVE_UP)
