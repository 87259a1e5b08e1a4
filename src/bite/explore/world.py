"""A few real engines (bite.engine.Engine, what BITE.py runs) on a network whose every
step is chosen by the caller: deliver this message, lose or duplicate that one, answer a
method call, let a robot's next deadline come, end a behaviour, write a fact, kill a robot
or start it again.

Nothing happens by itself, so a test can script a case step by step and check the
actions and state that follow (the rule tables, test/unit/rules/), and an explorer can
enumerate the choices a real run could make in any state (`choices`). What stands
around each engine is the least that answers it: the standard Allocate/Vote methods
(or others by name; a method it does not run, a user's own or any under `any_answer`,
answers each way its contract allows: bite.explore.answers), behaviours that are only the entries they run (they end, or write
the facts their termination reads, when told), and condition facts sent as the
knowledge base sends them (to every teammate, in a FACT message; the engine reads the
condition facts of a FACT itself), or, with `knowledge`, each robot's real knowledge
base (bite.explore.knowing), its own messages and deadlines among the world's. `run(seconds)` is the fault-free fair continuation:
messages delivered in the order sent, calls answered, deadlines met in time order.
"""
from __future__ import annotations

import io
import pickle
from dataclasses import dataclass, field
from typing import Callable, Dict, FrozenSet, Iterable, List, Mapping, Optional, Sequence, Tuple

from bite import protocols
from bite.engine import Engine
from bite.engine.config import EngineConfig
from bite.engine.snapshot import digest as digest_of
from bite.explore.answers import allowed
from bite.explore.knowing import Knowing, owe
from bite.knowledge.base import Deliver, ToEngine
from bite.knowledge.facts import Fact
from bite.knowledge.stackfeed import status_view
from bite.plan.model import Plan
from bite.team.messages import (FACT, CallAllocate, CallVote, EngineEvent, Entry, Halt,
                                Inform, Send, StartEntry, StopEntry, TeamMsg)

LATENCY = 0.001     # seconds a delivered message took, in `run`
MOMENT = 1e-6       # how long after its deadline a robot's tick comes


@dataclass(frozen=True)
class Flight:
    """A team message on its way from `sender` to `receiver`."""
    sender: str
    receiver: str
    msg: TeamMsg


@dataclass(frozen=True)
class Happened:
    """An event a robot published, and when."""
    at: float
    robot: str
    event: EngineEvent


@dataclass
class World:
    plan: Plan
    robots: Sequence[str]
    config: EngineConfig = field(default_factory=EngineConfig)
    methods: Optional[Mapping[str, Callable[..., object]]] = None
    any_answer: bool = False    # every method answered every way its contract allows
    knowledge: bool = False     # each robot runs its knowledge base (bite.explore.knowing)

    def __post_init__(self) -> None:
        team = tuple(sorted(self.robots))
        self.team = team
        self.engines: Dict[str, Engine] = {r: Engine(r, self.plan, team, self.config)
                                           for r in team}
        self.now = 0.0
        self.flights: List[Flight] = []
        self.calls: List[Tuple[str, object]] = []         # unanswered method calls
        self.running: Dict[str, Dict[str, Entry]] = {r: {} for r in team}
        self.happened: List[Happened] = []
        self.halted: Dict[str, Halt] = {}
        self.dead: List[str] = []
        # (a, b): robot b started again, and a had halted before anything of b's new
        # start reached it (so a could not take b back; bite.explore.properties)
        self.unheard: set = set()
        self.cuts: set = set()       # (sender, receiver): what is sent on these is lost
        self.written: set = set()    # (robot, key): the keys behaviours wrote
        self.facts: List[Fact] = []  # ... and the facts they wrote, in order
        # each barrier a robot completed, with who held whom failed as it did
        self.decided: Dict[str, Dict[str, FrozenSet[Tuple[str, str]]]] = \
            {r: {} for r in team}
        self._methods = dict(self.methods if self.methods is not None else
                             {**protocols.ALLOCATE_METHODS, **protocols.VOTE_METHODS})
        self._versions = 0                                  # fact versions, world-wide
        self.knowing: Dict[str, Knowing] = (
            {r: Knowing(r, self.plan, team) for r in team} if self.knowledge else {})
        self._digests: Dict[str, str] = {}                  # World.digest

    # ------------------------------------------------------------- the steps
    def start(self) -> None:
        for robot in self.team:
            self._apply(robot, self.engines[robot].start(self.now))

    def deliver(self, index: int = 0) -> None:
        """The `index`th message in flight arrives."""
        flight = self.flights.pop(index)
        if flight.receiver in self.dead:
            return
        if flight.receiver not in self.halted:
            self.unheard.discard((flight.receiver, flight.sender))
        knowing = self.knowing.get(flight.receiver)
        if knowing is not None and knowing.feed.wants(flight.msg, self.now):
            self._apply(flight.receiver, knowing.kb.on_message(flight.msg, self.now))
        self._apply(flight.receiver,
                    self.engines[flight.receiver].on_message(flight.msg, self.now))

    def lose(self, index: int = 0) -> Flight:
        """The `index`th message in flight never arrives."""
        return self.flights.pop(index)

    def answers(self, index: int) -> int:
        """How many answers the `index`th call may get: 1 for a method this world runs,
        every answer the contract allows for another (bite.explore.answers)."""
        robot, call = self.calls[index]
        return 1 if self._runs(call.method) else max(1, len(allowed(call, robot)))

    def answer(self, index: int = 0, choice: int = 0, given: object = None) -> None:
        """The `index`th method call is answered: by its method, or with the `choice`th
        answer the contract allows when this world does not run the method, or with
        `given` (an Assignment or a Choice) whatever either would say."""
        robot, call = self.calls.pop(index)
        if robot in self.dead:
            return
        engine = self.engines[robot]
        assert isinstance(call, (CallAllocate, CallVote))
        if given is not None:
            got = given
        elif self._runs(call.method):
            try:
                got = self._methods[call.method](call.nodes, call.team, robot)
            except protocols.ProtocolError as error:
                self._apply(robot, engine.on_method_error(call.request, str(error),
                                                          self.now))
                return
        else:
            options = allowed(call, robot)
            if not options:
                self._apply(robot, engine.on_method_error(
                    call.request, f"no answer allowed for nodes {list(call.nodes)}",
                    self.now))
                return
            got = options[choice]
        if isinstance(call, CallAllocate):
            actions = engine.on_allocate_answer(call.request, got.node, got.team,
                                                got.params, self.now)
        else:
            actions = engine.on_vote_answer(call.request, got.node, got.params, self.now)
        self._apply(robot, actions)

    def take(self, robot: str, entry: str, *args: object) -> None:
        """`robot`'s engine takes one input by name (`on_abandon`, ...) at the world's
        clock, and what it does is carried out (a rule table's shell event)."""
        self._apply(robot, getattr(self.engines[robot], entry)(*args, self.now))

    def runs_method(self, index: int) -> bool:
        """Whether the `index`th call is answered by a method this world runs (else:
        one of the answers its contract allows, chosen)."""
        return self._runs(self.calls[index][1].method)

    def _runs(self, method: str) -> bool:
        return not self.any_answer and method in self._methods

    def tick(self, robot: str) -> None:
        """`robot`'s next deadline comes (the world's clock moves on to it if later).
        It comes a moment after it is due: the engine's tests are strict ("silent for
        more than its timeout"), so at the very instant of next_deadline() on_tick may
        find nothing to do and name the same deadline again. BITE.py and the simulation
        never tick at that instant exactly; a world that did would tick for ever."""
        engine = self.engines[robot]
        self.now = max(self.now, self.deadline(robot) + MOMENT)
        self._apply(robot, engine.on_tick(self.now))
        knowing = self.knowing.get(robot)
        if knowing is not None:
            self._apply(robot, knowing.kb.on_tick(self.now))

    def deadline(self, robot: str) -> float:
        """When `robot` next has something to do by itself: its engine's next deadline,
        or its knowledge base's if sooner."""
        due = self.engines[robot].next_deadline()
        knowing = self.knowing.get(robot)
        return due if knowing is None else min(due, knowing.kb.next_deadline())

    def tick_knowledge(self, robot: str) -> None:
        """`robot`'s knowledge base alone is ticked at its next deadline (its main node
        has halted, and the knowledge base's node runs on)."""
        kb = self.knowing[robot].kb
        self.now = max(self.now, kb.next_deadline() + MOMENT)
        self._apply(robot, kb.on_tick(self.now))

    def write(self, robot: str, key: str, value: str = "True") -> None:
        """A behaviour of `robot` wrote key := value: its engine takes it, and a FACT
        message goes to each teammate, as its knowledge base sends a condition fact."""
        self.written.add((robot, key))
        knowing = self.knowing.get(robot)
        if knowing is not None:
            actions = knowing.kb.local_update(key, value, self.now)
            fact = knowing.kb.store.believed(key)
            knowing.made[fact.ident] = self.now
            self.facts.append(fact)
            self._apply(robot, actions)
            return
        self._versions += 1
        fact = Fact(self._versions, robot, key, value)
        self.facts.append(fact)
        self._apply(robot, self.engines[robot].on_fact(fact, self.now))
        others = tuple(m for m in self.team if m != robot)
        msg = TeamMsg(sender=robot, kind=FACT, recipients=others,
                      seqs=tuple(1 for _ in others), facts=(fact,))
        self.flights.extend(Flight(robot, other, msg) for other in others
                            if other not in self.dead and (robot, other) not in self.cuts)

    def finishing(self, robot: str) -> Optional[Entry]:
        """The entry whose behaviour `robot` would finish next: the deepest it runs whose
        termination reads a key that does not hold for `robot` and that it has not
        written itself (what a behaviour does when its work is done), or None. A robot
        writes a key once: writing it again adds states and nothing else; a key a
        teammate wrote that never reached it (the teammate died first) it writes too."""
        if robot in self.dead or robot in self.halted:
            return None
        for entry in reversed(list(self.running[robot].values())):
            if self._unmet(robot, self.plan.nodes[entry.node].termconds):
                return entry
        return None

    def finish(self, robot: str) -> None:
        """`robot`'s behaviour of `finishing(robot)` finishes its work: it writes the
        keys its termination reads."""
        entry = self.finishing(robot)
        assert entry is not None, f"{robot} runs nothing it could finish"
        for key in self._unmet(robot, self.plan.nodes[entry.node].termconds):
            self.write(robot, key)

    def telling(self, robot: str) -> Optional[Entry]:
        """In a world that runs the knowledge bases, the entry whose behaviour `robot`
        would tell its teammates something next: the deepest it runs that depends on a
        key that is not a condition (dependencies.xml: what teammates running it want
        to hear) and that `robot` has not written (a behaviour says what it found once).
        """
        if not self.knowing or robot in self.dead or robot in self.halted:
            return None
        conditions = self.plan.condition_keys()
        for entry in reversed(list(self.running[robot].values())):
            if any(k not in conditions and (robot, k) not in self.written
                   for k in self.plan.dependency_keys(entry.node)):
                return entry
        return None

    def tell(self, robot: str) -> None:
        """`robot`'s behaviour of `telling(robot)` writes the keys it depends on."""
        entry = self.telling(robot)
        assert entry is not None, f"{robot} runs nothing that has news"
        conditions = self.plan.condition_keys()
        for key in self.plan.dependency_keys(entry.node):
            if key not in conditions and (robot, key) not in self.written:
                self.write(robot, key)

    def _unmet(self, robot: str, keys: Sequence[str]) -> List[str]:
        holds = self.engines[robot].facts.holds
        return [k for k in keys if (robot, k) not in self.written and not holds(k)]

    def end(self, robot: str, node: str, code: int = 1) -> None:
        """`robot`'s behaviour of the running entry of `node` exits with `code`."""
        entry = next(e for e in self.running[robot].values() if e.node == node)
        del self.running[robot][entry.ident]
        self._apply(robot, self.engines[robot].on_behavior_exit(entry.ident, code,
                                                                self.now))

    def duplicate(self, index: int = 0) -> None:
        """The `index`th message in flight will arrive twice."""
        self.flights.append(self.flights[index])

    def restart(self, robot: str) -> None:
        """Dead `robot`'s main node is started again (a new incarnation, rejoining the
        team where it is, as roslaunch's respawn does); its knowledge base, which lived
        on, gives it the condition facts written so far."""
        self.dead.remove(robot)
        self.unheard |= {(r, robot) for r in self.team if r != robot}
        old = self.engines[robot]
        engine = self.engines[robot] = Engine(robot, self.plan, self.team, self.config,
                                              incarnation=old.incarnation + 1)
        self.running[robot] = {}
        self.halted.pop(robot, None)
        self.decided[robot] = {}
        self._apply(robot, engine.start(self.now, rejoin=True))
        knowing = self.knowing.get(robot)
        if knowing is not None:
            knowing.main_node_restarted()
        facts = self.facts if knowing is None else \
            knowing.kb.store.believed_facts(self.plan.condition_keys())
        for fact in facts:
            self._apply(robot, engine.on_fact(fact, self.now))

    def kill(self, robot: str) -> None:
        """`robot` dies: what it sent and what was on its way to it are gone."""
        self.dead.append(robot)
        self.flights = [f for f in self.flights if robot not in (f.sender, f.receiver)]
        self.calls = [(r, c) for r, c in self.calls if r != robot]
        self.running[robot] = {}

    def run(self, seconds: float) -> None:
        """`seconds` of the fault-free fair continuation (`advance`), until the clock
        would pass now + `seconds` or everyone alive has halted and nothing is in flight."""
        until = self.now + seconds
        while self.advance(until):
            pass

    def advance(self, until: float, holding: str = "") -> bool:
        """One step of the fault-free fair continuation: a call answered (none of
        `holding`'s: a slow service), else the first message in flight delivered, else
        the earliest deadline of a live robot, if it is not past `until`. False when
        nothing is left to do by then (the clock moved on to `until`)."""
        answerable = next((i for i, (r, _c) in enumerate(self.calls) if r != holding),
                          None)
        if answerable is not None:
            self.answer(answerable)
        elif self.flights:
            self.now += LATENCY
            self.deliver(0)
        else:
            live = [r for r in self.team if r not in self.dead]
            if all(r in self.halted for r in live):
                return False
            due = {r: self.deadline(r) for r in live}
            robot = min(live, key=lambda r: (due[r], r))
            if due[robot] > until:
                self.now = max(self.now, until)
                return False
            self.tick(robot)
        return True

    # ----------------------------------------------------------- copies, digests
    def copy(self) -> "World":
        """An independent copy sharing only the plan (nobody changes a plan). Pickled
        and read back: several times faster than copy.deepcopy for a world of engines,
        which was two thirds of an exploration's time."""
        buffer = io.BytesIO()
        _PlanKeeper(buffer, self.plan).dump(self)
        return pickle.loads(buffer.getvalue())

    def digest(self, robot: str) -> str:
        """`robot`'s engine's digest, kept until that engine is next called (a step
        changes one engine: the others' digests are not computed again)."""
        known = self._digests.get(robot)
        if known is None:
            known = self.engines[robot].digest()
            if robot in self.knowing:
                known += digest_of(self.knowing[robot])
            self._digests[robot] = known
        return known

    # ----------------------------------------------------------- what is seen
    def events(self, robot: Optional[str] = None, kind: Optional[str] = None
               ) -> List[EngineEvent]:
        return [h.event for h in self.happened if (robot is None or h.robot == robot)
                and (kind is None or h.event.kind == kind)]

    def nodes_running(self, robot: str) -> List[str]:
        return sorted(e.node for e in self.running[robot].values())

    # ------------------------------------------------------------- internals
    def _apply(self, robot: str, actions: Iterable[object]) -> None:
        self._digests.pop(robot, None)
        known = self.decided[robot]
        for ident in self.engines[robot].rendezvous.book.completed():
            if ident not in known:
                known[ident] = frozenset((holder, held) for holder in self.team
                                         for held in self.engines[holder].failed)
        for action in actions:
            if isinstance(action, Send):
                self.flights.extend(Flight(robot, other, action.msg) for other in self.team
                                    if other != robot and other not in self.dead
                                    and (robot, other) not in self.cuts)
            elif isinstance(action, (CallAllocate, CallVote)):
                self.calls.append((robot, action))
            elif isinstance(action, StartEntry):
                self.running[robot][action.entry.ident] = action.entry
                if robot in self.knowing:
                    self.knowing[robot].started[action.entry.ident] = self.now
            elif isinstance(action, StopEntry):
                self.running[robot].pop(action.entry.ident, None)
                if robot in self.knowing:
                    self.knowing[robot].stopped(action.entry.ident)
            elif isinstance(action, EngineEvent):
                self.happened.append(Happened(self.now, robot, action))
            elif isinstance(action, Halt):
                self.halted[robot] = action
            elif isinstance(action, ToEngine):
                self._apply(robot, self.engines[robot].on_fact(action.fact, self.now))
            elif isinstance(action, Inform) and robot in self.knowing:
                self._apply(robot, self.knowing[robot].kb.on_inform(action.facts, self.now))
            elif isinstance(action, Deliver):
                self.knowing[robot].hand(action)
        knowing = self.knowing.get(robot)
        if knowing is not None:
            news = knowing.stacks.news(status_view(self.engines[robot]))
            if news is not None:
                self._apply(robot, knowing.kb.on_local_stack(news.items, self.now,
                                                             news.failed))
            owe(self.plan, self.facts, self.knowing, self.running, self.dead)


_PLANS: Dict[int, Plan] = {}     # the plans copies share, by id (few: one per world)


def _shared_plan(key: int) -> Plan:
    return _PLANS[key]


class _PlanKeeper(pickle.Pickler):
    """Pickles a world with its plan left out (named, not written). reducer_override is
    asked of fewer objects than persistent_id (not of strings, numbers or containers)."""

    def __init__(self, out: io.BytesIO, plan: Plan) -> None:
        super().__init__(out, protocol=pickle.HIGHEST_PROTOCOL)
        self._plan = plan
        _PLANS[id(plan)] = plan

    def reducer_override(self, obj: object) -> object:
        if obj is self._plan:
            return _shared_plan, (id(obj),)
        return NotImplemented
