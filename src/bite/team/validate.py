"""Which team-channel messages a node accepts: everything else is counted and ignored.

The channel is a global topic, so anything can arrive on it: other teams, old versions,
fuzzers. A message is taken only when its kind is known, its sender is a teammate and its
fields are shaped as that kind needs and of bounded size; the cause of each refusal is
counted, and the node never crashes on input.
"""
from __future__ import annotations

from typing import Collection, Optional

from bite.team.answers import parse_answers
from bite.team.messages import (ACK, ALL_KINDS, COMMIT, DIGEST, FACT, HEARTBEAT, NACK, READY,
                           TeamMsg)

MAX_TEXT = 256
MAX_ITEMS = 1024
MAX_VALUE = 65536
# A heartbeat's stack item names its entry's whole team (32 robots: about 300 characters)
MAX_STACK_ITEM = MAX_TEXT * 64


def sequences_fit(msg: TeamMsg) -> bool:
    """A knowledge message's sequences match its recipients: FACT and DIGEST one per
    recipient, ACK one and an incarnation per recipient, NACK some asked of its one
    recipient (the origin). Other kinds: True."""
    if msg.kind in (FACT, DIGEST):
        return len(msg.recipients) == len(msg.seqs)
    if msg.kind == ACK:
        return len(msg.recipients) == len(msg.seqs) == len(msg.incarnations)
    if msg.kind == NACK:
        return len(msg.recipients) == 1 and bool(msg.seqs)
    return True


def refusal(msg: TeamMsg, team: Collection[str]) -> Optional[str]:
    """Why `msg` is refused (a short cause), or None when it is acceptable."""
    if msg.kind not in ALL_KINDS:
        return "unknown_kind"
    if msg.sender not in team:
        return "foreign_sender"
    texts = [msg.barrier, msg.phase, *msg.team, *msg.nodes, *msg.recipients, *msg.heard]
    if any(len(t) > MAX_TEXT for t in texts) or \
            any(len(t) > MAX_STACK_ITEM for t in (*msg.stack, *msg.answers)):
        return "oversized"
    if any(len(seq) > MAX_ITEMS for seq in (msg.team, msg.nodes, msg.recipients, msg.seqs,
                                           msg.stack, msg.answers, msg.facts, msg.heard,
                                           msg.incarnations)):
        return "oversized"
    for fact in msg.facts:
        if not fact.key or not fact.origin or len(fact.key) > MAX_TEXT or \
                len(fact.origin) > MAX_TEXT or len(fact.value) > MAX_VALUE:
            return "bad_fact"
    if msg.kind in (READY, COMMIT) and (not msg.barrier or ":" not in msg.barrier):
        return "missing_barrier"
    if msg.kind == READY and msg.sender not in msg.team:
        return "bad_fields"
    if not sequences_fit(msg):
        return "bad_fields"
    if msg.kind == FACT and not msg.facts:
        return "bad_fields"
    if msg.kind == HEARTBEAT and msg.facts:
        return "bad_fields"
    if msg.via and (msg.kind not in (READY, COMMIT) or msg.via not in team or
                    msg.via == msg.sender):
        return "bad_fields"
    if msg.heard and (msg.kind != HEARTBEAT or msg.heard[0] != msg.sender):
        return "bad_fields"
    if msg.answers and (msg.kind != HEARTBEAT or parse_answers(msg.answers) is None):
        return "bad_fields"
    return None
