"""What one robot's engine asks its shell to do, in the order it asks: the Outbox.

Every part of the engine that acts (the coordinator, the plan stack) puts its actions
here, and each entry point hands the shell what it collected (`take`) in the order it is
to be carried out (`urgency`): every shell, BITE.py and the simulation alike, carries
them out in exactly that order, so a recorded story checks the order ROS runs. It also numbers the team
messages this robot sends (their `counter`, which receivers use to see duplicates) and
keeps the robot's message counters. One thread owns it, the engine's.
"""
from __future__ import annotations

from dataclasses import replace
from typing import List, Optional, Tuple

from bite.team.messages import (HEARTBEAT, CallAllocate, CallVote, Counters, EngineEvent,
                                Entry, Send, TeamMsg)
from bite.plan.model import Plan

RELAYED = "RELAYED"   # the counter of teammates' messages sent on (bite.engine.relay)


def urgency(action: object) -> int:
    """The class of an action in the order a batch is carried out (a stable sort keeps
    the order of decision within each class): first what teammates wait for (READY,
    COMMIT, a fact) and the allocate/vote call, which the shell runs in a thread of its
    own while it does the rest; then the local actions (stop, start, events, knowledge);
    last the heartbeats, which nobody waits for. A loaded robot's process stop or start
    takes milliseconds, and a READY queued behind it delays every teammate's decision."""
    if isinstance(action, Send):
        return 2 if action.msg.kind == HEARTBEAT else 0
    if isinstance(action, (CallAllocate, CallVote)):
        return 0
    return 1


class Outbox:
    """The actions of one robot's engine, in order, and its message counters."""

    def __init__(self, plan: Plan, incarnation: int) -> None:
        self.plan = plan
        self.incarnation = incarnation
        self.counters = Counters()
        self._counter = 0
        self._actions: List[object] = []

    def put(self, action: object) -> None:
        self._actions.append(action)

    def take(self) -> List[object]:
        """The actions collected since the last take, in the order to carry them out
        (`urgency`); the outbox is empty."""
        actions, self._actions = self._actions, []
        actions.sort(key=urgency)
        return actions

    def send(self, msg: TeamMsg, now: float) -> None:
        """`msg` to the team, numbered and stamped with this robot's incarnation."""
        self._counter += 1
        self.counters.count(self.counters.sent, msg.kind)
        self._actions.append(Send(replace(msg, counter=self._counter,
                                          incarnation=self.incarnation, stamp=now)))

    def send_on(self, msg: TeamMsg) -> None:
        """A teammate's `msg` sent on as it is (bite.engine.relay), with its sender's
        incarnation and stamp; counted apart from this robot's own (RELAYED)."""
        self.counters.count(self.counters.sent, RELAYED)
        self._actions.append(Send(msg))

    def received(self, kind: str) -> None:
        table = self.counters.received          # (once per message: no further call)
        table[kind] = table.get(kind, 0) + 1

    def dropped(self, cause: str) -> None:
        """A message left unread (bite.team.validate's causes and the engine's own): counted,
        and nothing else the message already brought about is lost."""
        self.counters.count(self.counters.dropped, cause)

    def event(self, kind: str, entry: Optional[Entry], detail: str = "", cause: str = "",
              barrier: str = "", team: Tuple[str, ...] = (), node: str = "",
              peer: str = "", error: str = "") -> None:
        """An event about the stack entry `entry`; one about robots (a failure, a
        readmission, the halt) has no entry and names them in `team`, and a merge at
        the root names the root's `node` and the members, before any entry exists. A
        disagreement names the teammate whose answer contradicts this robot's, `peer`."""
        if entry is not None:
            node, team = entry.node, entry.team
        behavior = self.plan.node(node).behavior if node else ""
        self._actions.append(EngineEvent(
            kind, node, behavior, team, entry.params if entry else "",
            entry.ident if entry else "", detail, cause, barrier, peer, error))
