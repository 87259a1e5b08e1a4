"""What a robot remembers of the barriers it is not at now.

The barrier a robot waits at lives in the engine. Around it the robot keeps: the outcome
of each barrier it completed (it answers a teammate's late READY there with a COMMIT of
that outcome, and knows a teammate still there is behind, not lost), READYs for barriers
it has not come to yet (a faster teammate's), COMMITs that came before it did, and when it
last answered each teammate's late READY (once per retry period, however many copies
arrive; the first time only two teammates answer, see first_answerers). Each is bounded
to the latest `limit` barriers, so a long mission keeps a constant memory. No plan is needed; the engine says what a barrier is.
"""
from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any, Dict, Hashable, Optional, Tuple

from bite.knowledge.facts import Fact


@dataclass(frozen=True)
class Outcome:
    """What a completed barrier decided from, alike on every member that counted."""

    team: Tuple[str, ...]          # the members whose READY counted
    candidates: Tuple[str, ...]    # C: the options whose preconditions hold
    facts: Tuple[Fact, ...]        # the merged condition facts C was computed from


NO_OUTCOME = Outcome((), (), ())

ANSWERERS = 2   # the teammates that answer a late READY the first time it comes


def first_answerers(sender: str, team: Tuple[str, ...],
                    count: int = ANSWERERS) -> Tuple[str, ...]:
    """The members of `team` that answer `sender`'s late READY at once: the `count` that
    follow it in name order, round the team. The others answer only if it comes again
    (those answers did not reach it). Bounded so that a late READY costs the team a
    few COMMITs, not one from every teammate, each read by the whole team: with all
    answering, a 32-robot team's channel carried dozens of COMMITs a second for one
    late READY (bench/PROFILE.md)."""
    ring = sorted(m for m in set(team) if m != sender)
    start = next((i for i, m in enumerate(ring) if m > sender), 0)
    return tuple((ring[start:] + ring[:start])[:count])


@dataclass
class Early:
    """READYs for a barrier this robot has not come to yet."""

    readies: Dict[str, Tuple[Fact, ...]] = field(default_factory=dict)
    counts: Dict[str, Tuple[str, ...]] = field(default_factory=dict)
    nodes: Dict[str, Tuple[str, ...]] = field(default_factory=dict)


def remember(table: "OrderedDict[Any, Any]", key: Hashable, value: object,
             limit: int) -> None:
    """table[key] = value as the newest entry, keeping the newest `limit`."""
    table[key] = value
    table.move_to_end(key)
    while len(table) > limit:
        table.popitem(last=False)


class BarrierBook:
    def __init__(self, limit: int) -> None:
        self.limit = limit
        self._completed: "OrderedDict[str, Outcome]" = OrderedDict()
        self._early: "OrderedDict[str, Early]" = OrderedDict()
        self._early_commits: "OrderedDict[str, Outcome]" = OrderedDict()
        self._answered: "OrderedDict[str, Dict[str, float]]" = OrderedDict()
        self._late: "OrderedDict[str, Dict[str, float]]" = OrderedDict()

    # completed barriers
    def complete(self, ident: str, outcome: Outcome) -> None:
        remember(self._completed, ident, outcome, self.limit)

    def outcome(self, ident: str) -> Optional[Outcome]:
        return self._completed.get(ident)

    def completed(self) -> Dict[str, Outcome]:
        """The barriers completed here (the latest `limit`), each with its outcome."""
        return dict(self._completed)

    def __contains__(self, ident: object) -> bool:
        """Whether this robot completed barrier `ident` (among the latest `limit`)."""
        return ident in self._completed

    def answer_due(self, ident: str, sender: str, now: float, retry: float) -> bool:
        """Whether `sender`'s late READY at completed `ident` is to be answered now (not
        within `retry` seconds of the last answer to it); if so, counts it answered."""
        answered = self._answered.get(ident)
        if answered is not None and now - answered.get(sender, -1e9) < retry:
            return False
        if answered is None:
            answered = {}
            remember(self._answered, ident, answered, self.limit)
        answered[sender] = now
        return True

    def late_again(self, ident: str, sender: str, now: float, retry: float) -> bool:
        """Whether `sender`'s late READY at completed `ident` came before, `retry`
        seconds ago or more (it was not answered, or the answers were lost); the first
        one is noted."""
        seen = self._late.get(ident)
        if seen is None:
            seen = {}
            remember(self._late, ident, seen, self.limit)
        return now - seen.setdefault(sender, now) >= retry

    # barriers not come to yet
    def early_ready(self, ident: str, sender: str, facts: Tuple[Fact, ...],
                    nodes: Tuple[str, ...], team: Tuple[str, ...]) -> None:
        early = self._early.get(ident)
        if early is None:
            early = Early()
            remember(self._early, ident, early, self.limit)
        early.readies.setdefault(sender, facts)
        early.nodes.setdefault(sender, nodes)
        early.counts[sender] = team

    def has_early(self, ident: str) -> bool:
        return ident in self._early

    def take_early(self, ident: str) -> Optional[Early]:
        """The READYs that came for `ident` before this robot (forgotten here)."""
        return self._early.pop(ident, None)

    def early_commit(self, ident: str, outcome: Outcome) -> None:
        remember(self._early_commits, ident, outcome, self.limit)

    def take_early_commit(self, ident: str) -> Optional[Outcome]:
        return self._early_commits.pop(ident, None)
