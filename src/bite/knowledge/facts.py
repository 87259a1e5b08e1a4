"""Facts, their versions, and FUSE: how a robot merges what it hears into one belief.

Every update is a new version (key, value, origin, Lamport clock), even when it repeats the
value, so counting behaviours see every report. A version's identity is (origin, clock):
receiving it twice changes nothing. FUSE policies decide which version of a key is
believed; `latest` orders versions by (clock, origin), so every robot that holds the same
versions believes the same value whatever order they arrived in.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

TRUE = "True"
FALSE = "False"
TEAM_KEY = "Team"   # the original's key for the sub-team of a behaviour's entry
TEAM_ORIGIN = ""    # the origin of a change of an entry's team: no robot's, never fused


@dataclass(frozen=True, order=True)
class Fact:
    """One version of one key. Ordered by (clock, origin): the `latest` total order."""

    clock: int
    origin: str
    key: str
    value: str

    @property
    def ident(self) -> Tuple[str, int]:
        return (self.origin, self.clock)


class FusePolicy:
    """Chooses the believed version of a key between the current one and a newcomer."""

    name = "abstract"

    def prefer(self, current: Optional[Fact], incoming: Fact, arrival: int,
               current_arrival: int) -> bool:
        """True when `incoming` should replace `current` as the believed version."""
        raise NotImplementedError


class Latest(FusePolicy):
    """Last writer by logical clock, ties broken by robot name: all robots converge."""

    name = "latest"

    def prefer(self, current: Optional[Fact], incoming: Fact, arrival: int,
               current_arrival: int) -> bool:
        return current is None or (incoming.clock, incoming.origin) > (current.clock,
                                                                         current.origin)


class TrustAll(FusePolicy):
    """The original BITE: whatever arrived last is believed (robots may disagree)."""

    name = "trust_all"

    def prefer(self, current: Optional[Fact], incoming: Fact, arrival: int,
               current_arrival: int) -> bool:
        return current is None or arrival > current_arrival


class Priority(FusePolicy):
    """A ranking of robots settles conflicts: a higher-ranked origin wins; within one
    origin the later clock wins. Robots not ranked come after all ranked ones."""

    name = "priority"

    def __init__(self, ranking: Sequence[str]) -> None:
        self.rank = {robot: i for i, robot in enumerate(ranking)}

    def _key(self, fact: Fact) -> Tuple[int, str]:
        return (self.rank.get(fact.origin, len(self.rank)), fact.origin)

    def prefer(self, current: Optional[Fact], incoming: Fact, arrival: int,
               current_arrival: int) -> bool:
        if current is None:
            return True
        if incoming.origin == current.origin:
            return incoming.clock > current.clock
        return self._key(incoming) < self._key(current)


def make_policy(name: str, ranking: Sequence[str] = ()) -> FusePolicy:
    """The policy called `name`; ValueError with the known names otherwise."""
    factories: Mapping[str, Callable[[], FusePolicy]] = {
        "latest": Latest, "trust_all": TrustAll, "priority": lambda: Priority(ranking)}
    if name not in factories:
        raise ValueError(f"unknown FUSE policy '{name}'; use one of {sorted(factories)}")
    return factories[name]()


class KnowledgeStore:
    """One robot's W: every version it holds, and the believed version per key."""

    def __init__(self, policy: Optional[FusePolicy] = None) -> None:
        self.policy = policy or Latest()
        self._believed: Dict[str, Fact] = {}
        self._arrival: Dict[str, int] = {}
        self._seen: Dict[Tuple[str, int], Fact] = {}
        self._arrivals = 0
        self.clock = 0

    def tick(self) -> int:
        """Advance the Lamport clock for a local event and return the new time."""
        self.clock += 1
        return self.clock

    def observe_clock(self, clock: int) -> None:
        """Lamport receive rule: never fall behind a clock we have seen."""
        if clock > self.clock:
            self.clock = clock

    def write(self, origin: str, key: str, value: str) -> Fact:
        """A local update: a new version stamped with this robot's next clock."""
        fact = Fact(self.tick(), origin, key, value)
        self.fuse(fact)
        return fact

    def fuse(self, fact: Fact) -> bool:
        """Take in a version; False when it was already held (a duplicate)."""
        if fact.ident in self._seen:
            return False
        self.observe_clock(fact.clock)
        self._seen[fact.ident] = fact
        self._arrivals += 1
        current = self._believed.get(fact.key)
        if self.policy.prefer(current, fact, self._arrivals, self._arrival.get(fact.key, 0)):
            self._believed[fact.key] = fact
            self._arrival[fact.key] = self._arrivals
        return True

    def fuse_all(self, facts: Iterable[Fact]) -> List[Fact]:
        """Fuse several; return the ones that were new."""
        return [f for f in facts if self.fuse(f)]

    def has(self, fact: Fact) -> bool:
        return fact.ident in self._seen

    def value(self, key: str) -> str:
        """The believed value; an unknown key reads as 'False' (docs/algorithm.md §1)."""
        fact = self._believed.get(key)
        return fact.value if fact else FALSE

    def holds(self, key: str) -> bool:
        """A condition holds iff its believed value is the string 'True'."""
        return self.value(key) == TRUE

    def believed(self, key: str) -> Optional[Fact]:
        return self._believed.get(key)

    def believed_facts(self, keys: Iterable[str]) -> List[Fact]:
        """The believed version of each key that has one, sorted by key."""
        return [self._believed[k] for k in sorted(set(keys)) if k in self._believed]

    def snapshot(self) -> Dict[str, str]:
        return {k: f.value for k, f in sorted(self._believed.items())}
