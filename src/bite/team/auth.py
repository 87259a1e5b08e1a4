"""Team-message authentication: an HMAC over the contents, a sender and a counter.

With a team key, every message carries HMAC-SHA256 over a canonical encoding of all its
fields; a receiver drops messages whose tag does not verify (forged, or from a real
teammate's name without the key) and messages whose counter is not above the last one
accepted from the same sender and node family (replays). Counters start from the wall
clock in microseconds, so a restarted node never reuses one.
"""
from __future__ import annotations

import hashlib
import hmac
import json
import os
import stat
import time
from dataclasses import replace
from typing import Dict, Optional, Tuple

from bite.team.messages import ENGINE_KINDS, TeamMsg


class KeyFileError(Exception):
    """The team key file is missing, empty or readable by others."""


def load_key_file(path: str) -> bytes:
    """The key in `path`, which must be readable only by its owner (like ssh keys)."""
    try:
        mode = os.stat(path).st_mode
        with open(path, "rb") as handle:
            key = handle.read().strip()
    except OSError as error:
        raise KeyFileError(f"team key file {path}: {error.strerror}") from None
    if mode & (stat.S_IRWXG | stat.S_IRWXO):
        raise KeyFileError(f"team key file {path} is readable by others; run "
                           f"'chmod 600 {path}'")
    if not key:
        raise KeyFileError(f"team key file {path} is empty; write a secret into it")
    return key


def canonical(msg: TeamMsg) -> bytes:
    """Every field but the tag, in a fixed order."""
    body = [msg.sender, msg.kind, msg.counter, msg.barrier, list(msg.team),
            list(msg.nodes), msg.phase, msg.catchup,
            [[f.key, f.value, f.origin, f.clock] for f in msg.facts],
            list(msg.recipients), list(msg.seqs), list(msg.stack), list(msg.answers),
            list(msg.heard), msg.incarnation, list(msg.incarnations), round(msg.stamp, 6),
            msg.via]
    return json.dumps(body, separators=(",", ":"), ensure_ascii=True).encode("ascii")


def family(kind: str) -> str:
    """Each robot has two senders (its engine and its knowledge base), counted apart."""
    return "engine" if kind in ENGINE_KINDS else "knowledge"


class Authenticator:
    """Signs outgoing and checks incoming team messages for one node."""

    def __init__(self, key: bytes) -> None:
        self._key = key
        self._counter = int(time.time() * 1e6)
        self._last: Dict[Tuple[str, ...], int] = {}

    def next_counter(self) -> int:
        self._counter += 1
        return self._counter

    def sign(self, msg: TeamMsg) -> TeamMsg:
        """A copy sent on (bite.engine.relay) keeps its sender's counter: receivers
        order the sender's READYs by it, and check it per relaying teammate."""
        counter = msg.counter if msg.via else self.next_counter()
        stamped = replace(msg, counter=counter, tag=b"")
        tag = hmac.new(self._key, canonical(stamped), hashlib.sha256).digest()
        return replace(stamped, tag=tag)

    def check(self, msg: TeamMsg) -> Optional[str]:
        """None when authentic and fresh, else the cause: 'bad_tag' or 'replay'."""
        want = hmac.new(self._key, canonical(replace(msg, tag=b"")), hashlib.sha256).digest()
        if not hmac.compare_digest(want, bytes(msg.tag)):
            return "bad_tag"
        # a copy sent on (bite.engine.relay) is signed by the teammate that sent it on,
        # which sends the sender's messages on in the order it heard them
        slot = (msg.via, msg.sender, family(msg.kind)) if msg.via else \
            (msg.sender, family(msg.kind))
        if msg.counter <= self._last.get(slot, 0):
            return "replay"
        self._last[slot] = msg.counter
        return None
