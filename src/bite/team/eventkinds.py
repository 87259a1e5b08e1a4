"""The kinds of event a robot publishes on bite/events, and which of them a reader shows
with its detail: one table that the engine, the shells (BITE.py's log, the simulation's
story) and the tools (bite_mission, bite_monitor, bite_report) read, so that what each
of them shows cannot drift apart."""
from __future__ import annotations

START = "START"
STOP = "STOP"
DECISION = "DECISION"
FAILURE = "FAILURE"
HALT = "HALT"
DISAGREEMENT = "DISAGREEMENT"     # two robots' methods answered one question two ways
READMIT = "READMIT"               # a declaration withdrawn, or a restarted robot rejoins
MERGE = "MERGE"                   # parts of the team expand an entry again together
MASTER_LOST = "MASTER_LOST"       # BITE.py's own: the ROS master stopped answering
MASTER_BACK = "MASTER_BACK"

# about one stack entry: shown with its team and params
ENTRY_KINDS = frozenset({START, STOP, DECISION})
# the team changed, or did not agree: what a reader lists as the run's trouble
TEAM_NEWS = (FAILURE, DISAGREEMENT, READMIT, MERGE)
# the shell's news about its master
MASTER_NEWS = (MASTER_LOST, MASTER_BACK)
# whose detail (prose for people) every reader shows
DETAIL_SHOWN = frozenset(TEAM_NEWS + (HALT,) + MASTER_NEWS)
