"""What a robot keeps of the answers given at barriers: its own, and what its teammates'
heartbeats say they answered, and which contradictions it already named.

An answer can meet its contradiction either way round: this robot decides at a barrier a
teammate's heartbeat already told of, or a heartbeat tells of a barrier this robot
decided. Either way each (barrier, teammate) contradiction comes out once, whatever the
heartbeats repeat. Everything is bounded by the latest `limit` barriers, like the rest of
what a robot remembers of barriers (bite.engine.barrierbook). No plan, no stack: the engine
decides what a contradiction does to its stack (bite.engine).
"""
from __future__ import annotations

import itertools
from collections import OrderedDict
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

from bite.team.answers import Answer, disagree, parse_answers
from bite.engine.barrierbook import remember

RECENT = 4   # own decisions a heartbeat repeats beyond those behind the stack

Contradiction = Tuple[Answer, str, Answer]      # mine, the teammate, theirs


class AnswerBook:
    def __init__(self, robot: str, limit: int) -> None:
        self.robot = robot
        self.limit = limit
        self._mine: "OrderedDict[str, Answer]" = OrderedDict()          # by barrier
        self._theirs: Dict[str, Dict[str, Answer]] = {}                 # peer -> barrier ->
        self._heard: Dict[str, Tuple[str, ...]] = {}                    # peer -> as sent
        self._named: "OrderedDict[Tuple[str, str], bool]" = OrderedDict()

    def mine(self, barrier: str) -> Optional[Answer]:
        """This robot's answer at `barrier`, if it still remembers one."""
        return self._mine.get(barrier)

    def decided(self, answer: Answer) -> List[Contradiction]:
        """This robot answered `answer`: the contradictions with what teammates already
        said they answered at the same barrier."""
        remember(self._mine, answer.barrier, answer, self.limit)
        return self._new([(answer, peer, said[answer.barrier])
                          for peer, said in self._theirs.items() if answer.barrier in said])

    def heard(self, peer: str, items: Sequence[str]) -> List[Contradiction]:
        """`peer`'s heartbeat told its recent answers: the contradictions with this
        robot's at the same barriers. A heartbeat that repeats the last one is no news."""
        if self._heard.get(peer) == tuple(items):
            return []
        self._heard[peer] = tuple(items)
        said = parse_answers(items) or ()
        self._theirs[peer] = {a.barrier: a for a in said}
        return self._new([(self._mine[a.barrier], peer, a) for a in said
                          if a.barrier in self._mine])

    def recent(self, behind_stack: Iterable[str]) -> Tuple[str, ...]:
        """What a heartbeat tells: the answers behind the entries on the stack (the
        barriers that pushed them), then the last few decisions, as formatted."""
        barriers = [b for b in behind_stack if b in self._mine]
        barriers += [b for b in itertools.islice(reversed(self._mine), RECENT)
                     if b not in barriers]
        return tuple(self._mine[b].format() for b in barriers)

    def _new(self, pairs: List[Contradiction]) -> List[Contradiction]:
        found = []
        for mine, peer, theirs in pairs:
            if (mine.barrier, peer) in self._named or \
                    not disagree(mine, self.robot, theirs, peer):
                continue
            remember(self._named, (mine.barrier, peer), True, self.limit)
            found.append((mine, peer, theirs))
        return found
