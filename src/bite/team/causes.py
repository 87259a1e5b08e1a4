"""What an event is about, as a word a program can compare.

Each event on bite/events carries a `cause` (one of these, or empty where the kind says
it all: a START, an ordinary DECISION) and the `barrier` it concerns, if any. `detail`
says the same in prose for people and may change wording; the monitor, the report, the
mission node, the story checks and the tests read `cause` and `barrier`.
"""
from __future__ import annotations

from typing import FrozenSet

# FAILURE: a behaviour process
BEHAVIOUR_RETURNED = "behaviour_returned"    # run() returned; the entry stays
BEHAVIOUR_CRASHED = "behaviour_crashed"      # non-zero exit; started again
BEHAVIOUR_GAVE_UP = "behaviour_gave_up"      # crashed once too often; not started again
                                             # (and the HALT's, with on_gave_up "halt")
BEHAVIOUR_KILLED = "behaviour_killed"        # alive a grace after its stop; killed
# FAILURE: a teammate declared failed
ROBOT_SILENT = "robot_silent"                # not heard for the failure timeout
ROBOT_DIVERGED = "robot_diverged"            # heard, but at another barrier for too long
ROBOT_STOPPED = "robot_stopped"              # it halted with an error: it does no more
DECLARED_FAILED: FrozenSet[str] = frozenset({ROBOT_SILENT, ROBOT_DIVERGED, ROBOT_STOPPED})
# FAILURE, then HALT: an allocation or vote method gave no usable answer
METHOD_FAILED = "method_failed"
# DECISION without a new entry
NO_CHILD = "no_child"                        # no child's preconditions hold: a leaf
NO_FOLLOWER = "no_follower"                  # no follower's preconditions hold
NO_NEW_ENTRY: FrozenSet[str] = frozenset({NO_CHILD, NO_FOLLOWER})   # nothing pushed
# HALT
PLAN_FINISHED = "plan_finished"
MASTER_LOST = "master_lost"                  # the ROS master stayed away
# READMIT
RESTARTED = "restarted"                      # heard with a new incarnation
HEARD_AGAIN = "heard_again"                  # a robot declared failed hears us again
# MERGE
MERGE_ENTRY = "merge_entry"                  # the team expands an entry again as one
MERGE_ROOT = "merge_root"                    # the team chooses the root's node again
FINISHED_APART = "finished_apart"            # half the team or more finished meanwhile
# DISAGREEMENT: whose answers
ALLOCATION = "allocation"
VOTE = "vote"
