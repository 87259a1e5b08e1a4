"""What one robot knows of one teammate's standing: the Teammate record.

Each teammate's standing is one record, changed only by its own methods (called through
bite.engine.peers), so a rule such as "a teammate that departed is not waited for" reads
one field, and no combination of flags can arise that no method makes. How far the
teammate is with the plan is one value (`Finish`): running, halted (it finished and still
answers late READYs), departed (halted, then quiet, or gone on without this robot and
finished since: apart, not a failure). Beside it, what this robot holds of it:
declared failed, heard in a new incarnation, to be settled with (stacks compared) after
a readmission or a rejoin, a repair its failure still owes, and whether its heartbeats
leave this robot out.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Optional

from bite.engine.config import HALTED as SAYS_HALTED, HALTED_NOT_OK, JOINING


class Finish(enum.Enum):
    RUNNING = "running"
    HALTED = "halted"
    DEPARTED = "departed"


# the members as plain names: the engine compares them on every message, and a lookup
# on the Enum class costs six times a module global's
RUNNING, HALTED, DEPARTED = Finish.RUNNING, Finish.HALTED, Finish.DEPARTED

# what a teammate's heartbeat calls for (Teammate.calls_for)
STOPPED, APART, UNSETTLED = "stopped", "apart", "unsettled"


@dataclass
class Teammate:
    name: str
    finish: Finish = RUNNING
    stopped: bool = False          # its node halted with an error: gone, not finished
    declared: bool = False         # this robot declared it failed
    declares_me: bool = False      # its heartbeats leave this robot out
    unsettled: bool = False        # readmitted or rejoined: compare stacks at its heartbeat
    restarted: bool = False        # heard with a new incarnation, not merged back yet
    repair_pending: bool = False   # failed while this robot decided: repaired later
    readmitted_at: Optional[float] = None
    incarnation: int = 0           # the start of its node last heard (0: none said)
    joining: bool = False          # its last heartbeat: started again, not taken back yet

    @property
    def halted(self) -> bool:
        """It finished the plan (halted, or departed since)."""
        return self.finish is not RUNNING

    def calls_for(self) -> str:
        """What this teammate's last heartbeat calls for: STOPPED (it halted with an
        error), APART (it finished apart from this robot: heard again after a
        readmission, or its heartbeats leave this robot out), UNSETTLED (compare stacks:
        readmitted or rejoined), or "" (nothing)."""
        if self.stopped:
            return STOPPED
        if self.finish is not RUNNING and (self.unsettled or self.declares_me):
            return APART
        return UNSETTLED if self.unsettled else ""

    def starts(self, incarnation: int) -> None:
        """A message says its node started at `incarnation`, later than any known."""
        self.incarnation = incarnation

    def told(self, phase: str, leaves_me_out: bool) -> None:
        """Its heartbeat: the phase it is in (halted, halted with an error, joining)
        and whether the members it counts leave this robot out."""
        if phase == SAYS_HALTED:
            self.finished()
        elif phase == HALTED_NOT_OK:
            self.stopped = True
        self.declares_me = leaves_me_out
        self.joining = phase == JOINING

    def finished(self) -> None:
        """Its heartbeat says it halted (ok): still waited for at barriers, it answers
        late READYs with COMMIT."""
        if self.finish is RUNNING:
            self.finish = HALTED

    def departed(self) -> None:
        """Halted, and then quiet (or it went on without this robot and finished)."""
        assert self.halted, f"{self.name} departs only after it halted"
        self.finish = DEPARTED

    def declare(self) -> None:
        self.declared = True

    def readmit(self, now: float) -> None:
        """Declared failed, it is heard again and hears this robot: counted again, and
        settled with at its next heartbeat; a departure and a repair it owed are void."""
        self.declared = False
        if self.finish is DEPARTED:
            self.finish = HALTED
        self.repair_pending = False
        self.readmitted_at = now
        self.unsettled = True

    def started_again(self) -> None:
        """Heard in a new incarnation: a stop it sent before no longer holds."""
        self.stopped = False

    def rejoining(self) -> None:
        """Started again while not held failed: it rejoins, not settled yet."""
        self.unsettled = True
        self.restarted = True

    def restarted_while_declared(self) -> None:
        """Heard in a new incarnation while declared failed: remembered, as the
        heartbeat that readmits it may be a later one."""
        self.restarted = True

    def merged_back(self) -> None:
        """A merge took it in after its restart."""
        self.restarted = False

    def settled(self) -> None:
        """Its stack and this robot's were compared after its readmission or rejoin."""
        self.unsettled = False

    def repair_later(self) -> None:
        """Failed while this robot decided: its repair waits until it monitors again."""
        self.repair_pending = True

    def repair_taken(self) -> None:
        """Its waiting repair is being judged now."""
        self.repair_pending = False
