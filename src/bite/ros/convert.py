"""Conversions between the core's dataclasses and the ROS messages of msg/."""
from __future__ import annotations

from typing import Iterable, List, Tuple

import rospy
from bite.msg import Event, Fact as FactMsg, StackEntry, TeamMessage

from bite.knowledge.facts import Fact
from bite.team.messages import EngineEvent, Entry, TeamMsg


def fact_to_ros(fact: Fact) -> FactMsg:
    return FactMsg(key=fact.key, value=fact.value, origin=fact.origin, clock=fact.clock)


def fact_from_ros(msg: FactMsg) -> Fact:
    return Fact(int(msg.clock), msg.origin, msg.key, msg.value)


def facts_from_ros(msgs: Iterable[FactMsg]) -> Tuple[Fact, ...]:
    return tuple(fact_from_ros(m) for m in msgs)


def team_to_ros(msg: TeamMsg) -> TeamMessage:
    return TeamMessage(stamp=rospy.Time.from_sec(msg.stamp) if msg.stamp else rospy.Time(),
                       sender=msg.sender, kind=msg.kind, counter=msg.counter,
                       barrier=msg.barrier, team=list(msg.team), nodes=list(msg.nodes),
                       phase=msg.phase, catchup=msg.catchup,
                       facts=[fact_to_ros(f) for f in msg.facts],
                       recipients=list(msg.recipients), seqs=list(msg.seqs),
                       stack=list(msg.stack), answers=list(msg.answers),
                       heard=list(msg.heard), incarnation=msg.incarnation,
                       incarnations=list(msg.incarnations), tag=bytes(msg.tag),
                       via=msg.via)


def team_from_ros(msg: TeamMessage) -> TeamMsg:
    return TeamMsg(sender=msg.sender, kind=msg.kind, counter=int(msg.counter),
                   barrier=msg.barrier, team=tuple(msg.team), nodes=tuple(msg.nodes),
                   phase=msg.phase, catchup=bool(msg.catchup),
                   facts=facts_from_ros(msg.facts), recipients=tuple(msg.recipients),
                   seqs=tuple(int(s) for s in msg.seqs), stack=tuple(msg.stack),
                   answers=tuple(msg.answers), heard=tuple(msg.heard),
                   incarnation=int(msg.incarnation),
                   incarnations=tuple(int(i) for i in msg.incarnations),
                   stamp=msg.stamp.to_sec(), tag=bytes(msg.tag), via=msg.via)


def event_to_ros(robot: str, event: EngineEvent) -> Event:
    return Event(stamp=rospy.Time.now(), robot=robot, kind=event.kind, node=event.node,
                 behavior=event.behavior, team=list(event.team), params=event.params,
                 entry=event.entry, detail=event.detail, cause=event.cause,
                 barrier=event.barrier, peer=event.peer, error=event.error)


def stack_to_ros(stack: Iterable[Entry], running: Iterable[str],
                 behaviors: dict) -> List[StackEntry]:
    live = set(running)
    return [StackEntry(id=e.ident, node=e.node, behavior=behaviors.get(e.node, ""),
                       team=list(e.team), params=e.params, running=e.ident in live)
            for e in stack]
