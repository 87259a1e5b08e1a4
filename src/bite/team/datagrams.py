"""Team messages as UDP datagrams: each message split into frames that fit one link MTU,
and put together again on the far side.

Why frames of our own: IP fragmentation loses a whole datagram with any of its pieces and
is dropped outright by many firewalls and Wi-Fi bridges, so no datagram here is larger
than `MAX_FRAME` (1400 bytes: a 1500-byte Ethernet or Wi-Fi MTU less the IPv4 and UDP
headers and room for a VPN's or PPPoE's own). A message larger than one frame (a long
fact value, a heartbeat of a deep stack) goes as up to `MAX_FRAMES` frames; losing one
loses the message, which BITE's protocol already sends again (READYs, NACKs, heartbeats).
A message larger than all of them is refused at the sender with an error naming it.

A frame: magic `BT`, version, the sender's message number (uint32), the frame's index and
the message's frame count (uint16 each), then its part of the payload. The payload is
opaque here (the ROS serialisation of bite/TeamMessage); no ROS in this module.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass, field
from typing import Dict, Hashable, List, Optional, Tuple

MAGIC = b"BT"
VERSION = 1
HEADER = struct.Struct("!2sBIHH")
MAX_FRAME = 1400
MAX_PART = MAX_FRAME - HEADER.size
MAX_FRAMES = 64                      # a message of at most 64 * 1389 bytes (~87 KiB)
MAX_MESSAGE = MAX_FRAMES * MAX_PART


class TooLarge(ValueError):
    """A message that no number of frames carries: its sender must send less."""


def frames(number: int, payload: bytes) -> List[bytes]:
    """`payload` as message `number`'s frames, each at most MAX_FRAME bytes."""
    count = max(1, -(-len(payload) // MAX_PART))
    if count > MAX_FRAMES:
        raise TooLarge(f"a team message of {len(payload)} bytes is larger than the "
                       f"{MAX_MESSAGE} bytes a datagram team channel carries")
    number &= 0xFFFFFFFF
    return [HEADER.pack(MAGIC, VERSION, number, i, count) +
            payload[i * MAX_PART:(i + 1) * MAX_PART] for i in range(count)]


@dataclass
class _Partial:
    parts: Dict[int, bytes] = field(default_factory=dict)
    count: int = 0
    first_seen: float = 0.0


class Reassembly:
    """The frames heard from each source, put together into messages. It keeps at most
    `keep` messages in parts, and none longer than `patience` seconds: a lost frame must
    not hold memory for ever. Why a frame was not taken is its return, counted by the
    caller: `foreign` (not a bite frame), `malformed` (a bite frame that cannot be)."""

    def __init__(self, keep: int = 256, patience: float = 5.0) -> None:
        self.keep, self.patience = keep, patience
        self._partial: Dict[Tuple[Hashable, int], _Partial] = {}

    def take(self, source: Hashable, frame: bytes, now: float
             ) -> Tuple[Optional[bytes], Optional[str]]:
        """(the whole payload once its last frame came, else None; a refusal or None)."""
        if len(frame) < HEADER.size or frame[:2] != MAGIC:
            return None, "foreign"
        _magic, version, number, index, count = HEADER.unpack_from(frame)
        if version != VERSION or count == 0 or count > MAX_FRAMES or index >= count:
            return None, "malformed"
        part = frame[HEADER.size:]
        if count == 1:
            return part, None
        self._forget_old(now)
        key = (source, number)
        partial = self._partial.get(key)
        if partial is None:
            partial = self._partial[key] = _Partial(count=count, first_seen=now)
        if partial.count != count:
            del self._partial[key]
            return None, "malformed"
        partial.parts[index] = part
        if len(partial.parts) < count:
            return None, None
        del self._partial[key]
        return b"".join(partial.parts[i] for i in range(count)), None

    def pending(self) -> int:
        """How many messages wait for a frame."""
        return len(self._partial)

    def _forget_old(self, now: float) -> None:
        for key in [k for k, p in self._partial.items()
                    if now - p.first_seen > self.patience]:
            del self._partial[key]
        while len(self._partial) >= self.keep:
            oldest = min(self._partial, key=lambda k: self._partial[k].first_seen)
            del self._partial[oldest]
