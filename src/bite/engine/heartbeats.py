"""When one robot tells its team where it is, and what it says: the Heartbeats.

A heartbeat goes out every heartbeat period, sooner when teammates may be waiting for
the news (a declaration, a readmission: at once) or the stack changed (after
stack_announce_delay). It names the running entries (bite.team.stackinfo), the barrier the
robot is at, its phase, the members it counts (empty: all), its recent answers
(bite.team.answers) and whom it hears (empty: everyone).
"""
from __future__ import annotations

from typing import Tuple

from bite.engine.answerbook import AnswerBook
from bite.engine.config import HALTED, HALTED_NOT_OK, EngineConfig
from bite.engine.outbox import Outbox
from bite.engine.peers import Peers
from bite.engine.planstack import PlanStack
from bite.engine.rendezvous import Rendezvous
from bite.team.messages import HEARTBEAT, TeamMsg


class Heartbeats:
    """The heartbeat schedule and message of one robot."""

    def __init__(self, robot: str, team: Tuple[str, ...], config: EngineConfig,
                 out: Outbox, stack: PlanStack, peers: Peers, rendezvous: Rendezvous,
                 answers: AnswerBook) -> None:
        self.robot, self.team, self.config, self.out = robot, team, config, out
        self.stack, self.peers = stack, peers
        self.rendezvous, self.answers = rendezvous, answers
        self.next = 0.0       # when the next one is due
        self.halted_ok = True  # once halted, how: a halt with an error says HALTED_NOT_OK

    def halted(self, ok: bool) -> None:
        """This robot halted, with an error unless `ok`: what its heartbeats say from now."""
        self.halted_ok = ok

    def announce(self, now: float) -> None:
        """The stack changed: tell the team soon, not at once. Teammates decide at
        about the same moment; a heartbeat sent by the first one to settle would reach
        the others while they still decide, one more message for each of them to read
        in the busiest moment of a transition. Nothing there waits for it (repair and
        routing read stacks on a scale of the failure timeout)."""
        soon = now + min(self.config.stack_announce_delay, self.config.heartbeat_period)
        self.next = min(self.next, soon)

    def at_once(self, now: float) -> None:
        """Teammates may be waiting at a barrier for the news: the next tick sends it."""
        self.next = min(self.next, now)

    def send(self, now: float, phase: str) -> None:
        """A heartbeat now. A robot declared failed is readmitted only once it hears its
        declarer again: a one-way link must not make a robot count a teammate that
        cannot hear it."""
        self.next = now + self.config.heartbeat_period
        if phase == HALTED and not self.halted_ok:
            phase = HALTED_NOT_OK
        failed = self.peers.failed
        view = tuple(m for m in self.team if m not in failed) if failed else ()
        barrier = self.rendezvous.open
        entries = self.stack.entries
        self.out.send(TeamMsg(sender=self.robot, kind=HEARTBEAT, stack=self.stack.described(),
                              team=view, barrier=barrier.ident if barrier else "",
                              phase=phase, answers=self.answers.recent(e.origin for e in entries),
                              heard=self.peers.liveness.hears(now)), now)
