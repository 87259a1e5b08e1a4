"""One robot's knowledge base (lines 21-25 of docs/algorithm.md): RECEIVE, FUSE, INFORM.

What makes it exact (the original looped, duplicated and dropped updates):
- every update is a new version (`bite.knowledge.facts.Fact`); duplicates are recognised by the
  version's identity and never fused or delivered twice;
- routing: the origin sends a version only to the teammates that need it: all of them for
  condition keys (every engine tests those), and for other keys the robots whose running
  behaviours depend on the key (dependencies.xml), as their heartbeats announce. Nothing is
  echoed back to the origin and nobody relays: the origin itself catches up a robot that
  starts depending on a key, with its versions made since that robot's start (delivered)
  and the believed version if it made it (fused only, so counters do not count the past);
- loss: each origin numbers what it sends each recipient; a recipient asks again (NACK) for
  gaps; a DIGEST (the last number sent to each) reveals lost tails, and is sent every
  digest period to each teammate that has not acknowledged (ACK: the last number it has,
  in order, of which start of this knowledge base) all that was sent to it. A quiet team
  exchanges no digests: once every teammate has acknowledged, nothing is due;
- delivery: every version that is new to this robot after an entry started is queued for
  that entry's behaviour process (`attach` returns the queue, so a process that starts late
  misses nothing, then `Deliver` actions stream the rest);
- team changes: when a running entry's sub-team changes (a teammate declared failed, one
  readmitted, two parts merged; the team of an entry, here, is its members not held
  failed), its behaviour process gets a `Team` version of origin
  TEAM_ORIGIN in the same stream, in order with the facts, so a behaviour that counts
  its teammates (the sample's Initialize) counts the team it has now.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Dict, Iterable, List, Optional, Sequence, Set, Tuple

from bite.knowledge.facts import TEAM_KEY, TEAM_ORIGIN, Fact, FusePolicy, KnowledgeStore
from bite.team.messages import (ACK, DIGEST, FACT, HEARTBEAT, KNOWLEDGE_KINDS, NACK, Counters,
                           Send, TeamMsg)
from bite.plan.model import Plan
from bite.knowledge.receipts import Receipts
from bite.team.stackinfo import StackItem, parse_stack
from bite.team.validate import sequences_fit


@dataclass(frozen=True)
class KbConfig:
    digest_period: float = 1.0
    nack_delay: float = 0.05
    ack_delay: float = 0.05     # answers to the digests of this long are sent together
    retry_period: float = 0.2
    backlog_limit: int = 10000


@dataclass(frozen=True)
class Deliver:
    """Hand `fact` to the behaviour processes of these local entries (their onReceive)."""

    entries: Tuple[str, ...]
    fact: Fact


@dataclass(frozen=True)
class ToEngine:
    """A condition fact a behaviour of this robot wrote, for the local engine (monitoring,
    barriers). Teammates' facts are not passed on: the engine reads the same FACT
    messages from the team channel, and the facts of its INFORMs it had first."""

    fact: Fact


class KnowledgeBase:
    """The knowledge base of `robot`; public methods return actions to carry out."""

    def __init__(self, robot: str, plan: Plan, team: Iterable[str],
                 policy: Optional[FusePolicy] = None, config: KbConfig = KbConfig(),
                 incarnation: int = 0) -> None:
        self.robot = robot
        self.plan = plan
        self.team = tuple(sorted(set(team)))
        self.config = config
        self.store = KnowledgeStore(policy)
        # Which start of this knowledge base this is (larger at every start: the ROS
        # node takes a millisecond clock). Its Lamport clock starts there, so the
        # versions of a restarted knowledge base come after, and never share an
        # identity with, those of its earlier starts.
        self.incarnation = incarnation
        self.store.clock = max(self.store.clock, incarnation)
        self._peer_incarnations: Dict[str, int] = {}
        self.condition_keys = plan.condition_keys()
        self.counters = Counters()
        self.local: Dict[str, StackItem] = {}
        self.backlog: Dict[str, List[Fact]] = {}
        self.peer_entries: Dict[str, Dict[str, StackItem]] = {}
        self._own: List[Tuple[float, Fact]] = []
        self._next_seq: Dict[str, int] = {}
        self._sent: Dict[str, Dict[int, Tuple[Tuple[Fact, ...], bool]]] = {}
        self.receipts = Receipts()          # what came of each teammate's sequences
        # per teammate, the last of our sequences it acknowledged having, in order, of this
        # start of ours (absent: it has not acknowledged this start)
        self._acked: Dict[str, int] = {}
        self._owed: Dict[str, float] = {}   # teammates whose digest we have to answer
        self._failed: Set[str] = set()      # held failed by our engine: sent no digests
        self._counter = 0
        self._team_changes = 0
        self._now = 0.0
        self._next_digest = 0.0
        self._out: List[object] = []
        # while the team is not known (a team of this robot alone): by sender, the last
        # heartbeat heard, read once it is (set_team)
        self._early_heartbeats: Dict[str, TeamMsg] = {}

    def set_team(self, team: Iterable[str], now: float) -> List[object]:
        """The team, once known (the original KnowledgeBase.py is not told it: it learns
        it from its main node's first stack). Teammates' heartbeats that came before are
        read now: over datagrams they arrive at once, and a knowledge base that had
        dropped them knew nothing of its teammates' entries until their next change, so
        a fact its behaviour wrote meanwhile went to nobody (legacy_3 over udp)."""
        self._now = now
        self.team = tuple(sorted(set(team)))
        early, self._early_heartbeats = self._early_heartbeats, {}
        for sender, msg in early.items():
            if sender in self.team and sender != self.robot:
                self._on_heartbeat(msg)
            else:
                self.counters.count(self.counters.dropped, "foreign_sender")
        return self._flush()

    # ----------------------------------------------------------------- reads
    def value(self, key: str) -> str:
        return self.store.value(key)

    def attach(self, entry: str) -> List[Fact]:
        """Every version queued for `entry` so far (empty for an unknown entry)."""
        return list(self.backlog.get(entry, ()))

    # ---------------------------------------------------------------- inputs
    def local_update(self, key: str, value: str, now: float,
                     to: Sequence[str] = ()) -> List[object]:
        """A behaviour of this robot wrote key := value: a new version, routed to the
        teammates that need it, and to those in `to` too (the original's broadcast)."""
        self._now = now
        fact = self.store.write(self.robot, key, value)
        self._own.append((now, fact))
        self._took(fact, local=True)
        listed = {m for m in to if m in self.team and m != self.robot}
        recipients = tuple(sorted(set(self._recipients(key)) | listed))
        if recipients:
            self._send_facts(recipients, (fact,), catchup=False)
        return self._flush()

    def on_local_stack(self, items: Sequence[StackItem], now: float,
                       failed: Iterable[str] = ()) -> List[object]:
        """The local engine's running entries changed (from its status), and whom it
        holds failed: an entry's team, for its behaviour, is its members not failed (a
        member that fails while the others go on with the entry stays in its team, and
        must not be waited for)."""
        self._now = now
        out = set(failed)
        self._failed = out
        current = {item.ident: replace(item, team=tuple(m for m in item.team
                                                        if m not in out))
                   for item in items}
        for ident in list(self.local):
            if ident not in current:
                del self.local[ident]
                self.backlog.pop(ident, None)
        for ident, item in current.items():
            if ident not in self.local:
                self.local[ident] = item
                self.backlog[ident] = []
            elif item.team != self.local[ident].team:
                self.local[ident] = item
                self._team_changed(ident, item.team)
        return self._flush()

    def _team_changed(self, ident: str, team: Tuple[str, ...]) -> None:
        """Entry `ident` runs on with `team`: tell its behaviour process (and one that
        attaches later) in its stream of versions."""
        self._team_changes += 1
        change = Fact(clock=self._team_changes, origin=TEAM_ORIGIN, key=TEAM_KEY,
                      value=",".join(team))
        self._queue((ident,), change)

    def on_inform(self, facts: Iterable[Fact], now: float) -> List[object]:
        """Facts the local engine collected at a barrier (INFORM from teammates)."""
        self._now = now
        for fact in facts:
            if self.store.fuse(fact):
                self._took(fact)
        return self._flush()

    def on_message(self, msg: TeamMsg, now: float) -> List[object]:
        self._now = now
        if msg.sender == self.robot:
            return self._flush()
        if msg.sender not in self.team:
            if msg.kind == HEARTBEAT and self.team == (self.robot,):
                self._early_heartbeats[msg.sender] = msg     # the team is not known yet
                return self._flush()
            return self._drop("foreign_sender")
        if msg.kind == HEARTBEAT:
            self._on_heartbeat(msg)
            return self._flush()
        if msg.kind not in KNOWLEDGE_KINDS:
            return self._flush()
        if not sequences_fit(msg):
            return self._drop("bad_fields")
        known = self._peer_incarnations.get(msg.sender)
        if known is not None and msg.incarnation < known:
            return self._drop("stale_incarnation")   # from before the sender restarted
        self._peer_incarnations[msg.sender] = msg.incarnation
        if known is not None and msg.incarnation > known:
            self._restarted(msg.sender)
        self.counters.count(self.counters.received, msg.kind)
        if msg.kind == FACT:
            self._on_fact(msg)
        elif msg.kind == NACK:
            self._on_nack(msg)
        elif msg.kind == DIGEST:
            self._on_digest(msg)
        elif msg.kind == ACK:
            self._on_ack(msg)
        return self._flush()

    def on_tick(self, now: float) -> List[object]:
        self._now = now
        if now >= self._next_digest:
            # also to teammates sent nothing yet, until they acknowledge this start: the
            # digest is how they learn this knowledge base's incarnation (a restarted
            # one must be caught up)
            self._next_digest = now + self.config.digest_period
            peers = tuple(m for m in self.team if m != self.robot and
                          m not in self._failed and self._unacknowledged(m))
            if peers:
                self._send(TeamMsg(sender=self.robot, kind=DIGEST, recipients=peers,
                                   seqs=tuple(self._next_seq.get(p, 1) - 1
                                              for p in peers)))
        if self._owed and now >= min(self._owed.values()) + self.config.ack_delay:
            peers = tuple(sorted(self._owed))
            self._owed.clear()
            self._send(TeamMsg(sender=self.robot, kind=ACK, recipients=peers,
                               seqs=tuple(self.receipts.contig(p) for p in peers),
                               incarnations=tuple(self._peer_incarnations.get(p, 0)
                                                  for p in peers)))
        for origin, missing in self.receipts.due(now, self.config.nack_delay,
                                                 self.config.retry_period):
            self._send(TeamMsg(sender=self.robot, kind=NACK, recipients=(origin,),
                               seqs=tuple(missing[:64])))
        return self._flush()

    def next_deadline(self) -> float:
        deadline = self._next_digest
        if self._owed:
            deadline = min(deadline, min(self._owed.values()) + self.config.ack_delay)
        return self.receipts.next_due(deadline, self.config.nack_delay,
                                      self.config.retry_period)

    # ------------------------------------------------------------ internals
    def _recipients(self, key: str) -> Tuple[str, ...]:
        if key in self.condition_keys:
            return tuple(m for m in self.team if m != self.robot)
        wanted = []
        for peer, entries in self.peer_entries.items():
            if peer != self.robot and any(key in self.plan.dependency_keys(item.node)
                                          for item in entries.values()
                                          if item.node in self.plan.nodes):
                wanted.append(peer)
        return tuple(sorted(wanted))

    def _took(self, fact: Fact, local: bool = False) -> None:
        """A version new to this robot: queue it for the running entries (and, if a
        local behaviour wrote it, tell the engine)."""
        if self.local:
            self._queue(tuple(sorted(self.local)), fact)
        if local and fact.key in self.condition_keys:
            self._out.append(ToEngine(fact))

    def _queue(self, entries: Tuple[str, ...], fact: Fact) -> None:
        """Hand `fact` to these entries' processes, and keep it in their backlogs for
        one that attaches later."""
        for ident in entries:
            queue = self.backlog.setdefault(ident, [])
            if len(queue) < self.config.backlog_limit:
                queue.append(fact)
        self._out.append(Deliver(entries, fact))

    def _send_facts(self, recipients: Sequence[str], facts: Tuple[Fact, ...],
                    catchup: bool) -> None:
        seqs = []
        for peer in recipients:
            seq = self._next_seq.get(peer, 1)
            self._next_seq[peer] = seq + 1
            self._sent.setdefault(peer, {})[seq] = (facts, catchup)
            seqs.append(seq)
        self._send(TeamMsg(sender=self.robot, kind=FACT, recipients=tuple(recipients),
                           seqs=tuple(seqs), facts=facts, catchup=catchup))

    def _on_fact(self, msg: TeamMsg) -> None:
        if self.robot not in msg.recipients:
            return
        seq = msg.seqs[msg.recipients.index(self.robot)]
        if not self.receipts.take(msg.sender, seq, self._now):
            self.counters.count(self.counters.dropped, "duplicate")
            return
        for fact in msg.facts:
            if self.store.fuse(fact) and not msg.catchup:
                self._took(fact)

    def _on_nack(self, msg: TeamMsg) -> None:
        if msg.recipients != (self.robot,):
            return
        sent = self._sent.get(msg.sender, {})
        for seq in msg.seqs:
            if seq in sent:
                facts, catchup = sent[seq]
                self._send(TeamMsg(sender=self.robot, kind=FACT, recipients=(msg.sender,),
                                   seqs=(seq,), facts=facts, catchup=catchup))

    def _on_digest(self, msg: TeamMsg) -> None:
        """The origin's last sequence for us: a lost tail shows up as a gap. It asks
        what we have: answered by an ACK (soon, with the others due)."""
        if self.robot not in msg.recipients:
            return
        self.receipts.told_last(msg.sender, msg.seqs[msg.recipients.index(self.robot)],
                                self._now)
        self._owed.setdefault(msg.sender, self._now)

    def _on_ack(self, msg: TeamMsg) -> None:
        """What a teammate has of ours, in order; counted only if it is of this start of
        ours (an answer to an earlier start's digest may arrive after a restart)."""
        if self.robot not in msg.recipients:
            return
        index = msg.recipients.index(self.robot)
        if msg.incarnations[index] != self.incarnation:
            self.counters.count(self.counters.dropped, "stale_incarnation")
            return
        self._acked[msg.sender] = max(self._acked.get(msg.sender, 0), msg.seqs[index])

    def _unacknowledged(self, peer: str) -> bool:
        """Whether `peer` has not acknowledged this start of ours, or all sent to it."""
        acked = self._acked.get(peer)
        return acked is None or acked < self._next_seq.get(peer, 1) - 1

    def _on_heartbeat(self, msg: TeamMsg) -> None:
        """A teammate's running entries: learn its interests, catch it up on new ones."""
        items = parse_stack(msg.stack)
        if items is None:
            self.counters.count(self.counters.dropped, "bad_fields")
            return
        known = self.peer_entries.get(msg.sender, {})
        current = {item.ident: item for item in items}
        self.peer_entries[msg.sender] = current
        for ident, item in current.items():
            if ident in known or item.node not in self.plan.nodes:
                continue
            self._catch_up(msg.sender, item)

    def _catch_up(self, peer: str, item: StackItem) -> None:
        keys = set(self.plan.dependency_keys(item.node))
        keys -= self.condition_keys
        if not keys:
            return
        since = [f for stamp, f in self._own if f.key in keys and stamp >= item.started]
        earlier = [f for f in self.store.believed_facts(keys)
                   if f.origin == self.robot and f not in since]
        already = self._sent_to(peer)
        since = [f for f in since if f.ident not in already]
        earlier = [f for f in earlier if f.ident not in already]
        if since:
            self._send_facts((peer,), tuple(since), catchup=False)
        if earlier:
            self._send_facts((peer,), tuple(earlier), catchup=True)

    def _restarted(self, peer: str) -> None:
        """`peer`'s knowledge base started again: it holds nothing and numbers what it
        sends from 1 again, so what we received from it is forgotten. What we send it
        keeps its numbers: it asks (NACK) for all it lacks and gets it again, and its
        behaviours, which had those versions from its earlier start, drop them by
        identity (bite.behavior). It is caught up too (fused, not handed to its
        behaviours) with the believed versions of every key it needs, whoever made
        them: its own from before the restart are only here now."""
        self.receipts.forget(peer)
        self._acked.pop(peer, None)
        keys = set(self.condition_keys)
        for item in self.peer_entries.get(peer, {}).values():
            if item.node in self.plan.nodes:
                keys |= set(self.plan.dependency_keys(item.node))
        facts = tuple(self.store.believed_facts(keys))
        if facts:
            self._send_facts((peer,), facts, catchup=True)

    def _sent_to(self, peer: str) -> Set[Tuple[str, int]]:
        return {f.ident for facts, _c in self._sent.get(peer, {}).values() for f in facts}

    def _send(self, msg: TeamMsg) -> None:
        self._counter += 1
        self.counters.count(self.counters.sent, msg.kind)
        self._out.append(Send(replace(msg, counter=self._counter, stamp=self._now,
                                      incarnation=self.incarnation)))

    def _drop(self, cause: str) -> List[object]:
        self.counters.count(self.counters.dropped, cause)
        return self._flush()

    def _flush(self) -> List[object]:
        out, self._out = self._out, []
        return out
