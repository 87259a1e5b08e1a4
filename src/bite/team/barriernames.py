"""How barriers are named, in one place.

Every member of a sub-team must compute the same name for the same decision, with no
message to agree on it: the name is the decision's kind and its subject's identity.
`expand:<entry>` is the allocation among an entry's children, `next:<entry>` the vote on
its follower once it terminated. A repair (a level re-allocated without a failed member)
has a subject of its own; a merge expands an entry, or votes on the root chain's node,
again under `<entry>.<generation>` (`root.<generation>` at the root), so merges of one
entry are told apart and a robot that counted fewer of them can tell a newer one. Names
arrive from teammates, so `parse_merge` takes any text and says None when it is not one.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Optional

EXPAND = "expand"
NEXT = "next"
ROOT = "root"        # merges at the root level are named after it


def entry_ident(*parts: object) -> str:
    """A short identity that every robot computes alike from the same decision."""
    text = "\x1f".join(str(p) for p in parts)
    return hashlib.sha1(text.encode("utf-8")).hexdigest()[:12]


def barrier_name(kind: str, subject: str) -> str:
    return f"{kind}:{subject}"


def kind_of(barrier: str) -> str:
    """EXPAND or NEXT (or whatever precedes the colon of a foreign name)."""
    return barrier.partition(":")[0]


def repair_subject(entry: str, member: str) -> str:
    """The subject of re-allocating entry `entry`'s level without `member`."""
    return entry_ident(entry, "repair", member)


def merge_subject(entry: str, generation: int) -> str:
    """The subject of the team's `generation`th merge at `entry` (or ROOT)."""
    return f"{entry}.{generation}"


def merge_prefix(kind: str, entry: str) -> str:
    """What every merge barrier of `entry` begins with, whatever its generation."""
    return barrier_name(kind, f"{entry}.")


def at_root(subject: str) -> bool:
    """Whether a merge's subject is the root level."""
    return subject.startswith(f"{ROOT}.")


@dataclass(frozen=True)
class Merge:
    kind: str            # EXPAND for an entry, NEXT for the root
    entry: str           # the entry merged at, or ROOT
    generation: int


def parse_merge(barrier: str) -> Optional[Merge]:
    """The merge `barrier` names, or None: an expansion of an entry or a vote at the
    root, with a generation."""
    kind, _colon, rest = barrier.partition(":")
    entry, dot, generation = rest.rpartition(".")
    if not dot or not generation.isdigit() or (kind, entry == ROOT) not in \
            ((EXPAND, False), (NEXT, True)):
        return None
    return Merge(kind, entry, int(generation))
