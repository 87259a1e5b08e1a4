"""A recorded run, read back with `rosbags` (pure Python; no ROS needed to read).

Registers the message definitions stored in the bag itself, so bags of older or newer
versions of our messages still read. Gives the events per robot (what `bite.runs.story`
checks), the status snapshots, the team-channel traffic and the per-node counters.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Sequence, Tuple


class NeedsRosbags(ImportError):
    """Reading a bag needs the rosbags package, which only the bag tools import."""

    def __init__(self) -> None:
        super().__init__("reading a bag needs the Python package rosbags, which is not "
                         "installed: pip install rosbags (or run make build, which "
                         "installs it into bite's venv)")


@dataclass(frozen=True)
class BagEvent:
    stamp: float
    robot: str
    kind: str
    node: str
    behavior: str
    team: Tuple[str, ...]
    params: str
    entry: str
    detail: str
    cause: str = ""       # (bags recorded before events had these read them as empty)
    barrier: str = ""
    peer: str = ""
    error: str = ""       # a crashed behaviour's exception (bite.behaviors.crashnote)


@dataclass(frozen=True)
class BagTeamMessage:
    stamp: float
    sender: str
    kind: str
    barrier: str
    facts: Tuple[Tuple[str, str, str, int], ...]
    recipients: Tuple[str, ...] = ()


@dataclass
class BagRun:
    events: List[BagEvent] = field(default_factory=list)
    team: List[BagTeamMessage] = field(default_factory=list)
    counters: Dict[Tuple[str, str], Dict[str, Dict[str, int]]] = field(default_factory=dict)
    # (stamp, robot, phase, stack as "node[team](params)", barrier, waiting for, failed)
    statuses: List[Tuple[float, str, str, Tuple[str, ...], str, Tuple[str, ...],
                         Tuple[str, ...]]] = field(default_factory=list)
    start: float = 0.0
    end: float = 0.0

    def robots(self) -> List[str]:
        return sorted({e.robot for e in self.events})


def merged(runs: Sequence[BagRun]) -> BagRun:
    """One run from the bags of one mission recorded beside several masters (a master per
    robot: each bag holds its own robots' events and the team messages they sent), in
    time order."""
    run = BagRun()
    for part in runs:
        run.events += part.events
        run.team += part.team
        run.counters.update(part.counters)
        run.statuses += part.statuses
    run.events.sort(key=lambda e: e.stamp)
    run.team.sort(key=lambda m: m.stamp)
    run.statuses.sort(key=lambda s: s[0])
    run.start = min((part.start for part in runs), default=0.0)
    run.end = max((part.end for part in runs), default=0.0)
    return run


def entry_text(node: str, team: Sequence[str], params: str) -> str:
    """How tools show a stack entry: node[team](params)."""
    return f"{node}[{','.join(team)}]" + (f"({params})" if params else "")


def _stamp(value: object) -> float:
    return float(getattr(value, "sec", 0)) + float(getattr(value, "nanosec", 0)) * 1e-9


def read_bag(path: str) -> BagRun:
    """Everything bite recorded in the bag at `path`, in time order. rosbags is
    imported here, not at the top: the live tools (bite_monitor without --bag) share
    this module's entry_text and run where rosbags is not installed."""
    try:
        from rosbags.rosbag1 import Reader
        from rosbags.typesys import Stores, get_typestore, get_types_from_msg
    except ImportError as error:
        raise NeedsRosbags() from error
    store = get_typestore(Stores.ROS1_NOETIC)
    run = BagRun()
    with Reader(path) as reader:
        types: Dict[str, object] = {}
        for conn in reader.connections:
            types.update(get_types_from_msg(conn.msgdef.data, conn.msgtype))
        store.register(types)
        run.start = reader.start_time * 1e-9
        run.end = reader.end_time * 1e-9
        for conn, _time, raw in reader.messages():
            msg = store.deserialize_ros1(raw, conn.msgtype)
            kind = conn.msgtype.rsplit("/", 1)[-1]
            if kind == "Event":
                run.events.append(BagEvent(_stamp(msg.stamp), msg.robot, msg.kind, msg.node,
                                           msg.behavior, tuple(msg.team), msg.params,
                                           msg.entry, msg.detail,
                                           getattr(msg, "cause", ""),
                                           getattr(msg, "barrier", ""),
                                           getattr(msg, "peer", ""),
                                           getattr(msg, "error", "")))
            elif kind == "TeamMessage":
                run.team.append(BagTeamMessage(
                    _stamp(msg.stamp), msg.sender, msg.kind, msg.barrier,
                    tuple((f.key, f.value, f.origin, int(f.clock)) for f in msg.facts),
                    tuple(msg.recipients)))
            elif kind == "Counters":
                run.counters[(msg.robot, msg.node)] = {
                    "sent": dict(zip(msg.sent_kinds, map(int, msg.sent))),
                    "received": dict(zip(msg.received_kinds, map(int, msg.received))),
                    "dropped": dict(zip(msg.dropped_causes, map(int, msg.dropped)))}
            elif kind == "Status":
                run.statuses.append((_stamp(msg.stamp), msg.robot, msg.phase,
                                     tuple(entry_text(e.node, e.team, e.params)
                                           for e in msg.stack),
                                     msg.barrier, tuple(msg.waiting_for), tuple(msg.failed)))
    run.events.sort(key=lambda e: e.stamp)
    run.team.sort(key=lambda m: m.stamp)
    return run
