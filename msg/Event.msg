# One stack event of one robot, published on <robot>/bite/events.
# kind: START, STOP, DECISION, FAILURE, DISAGREEMENT, HALT, READMIT, MERGE, MASTER_LOST,
# MASTER_BACK.
time stamp
string robot
string kind
string node
string behavior
string[] team
string params
string entry            # the stack entry's identity
string detail           # prose for people: what happened and why
string cause            # for programs: a word of bite.team.causes (robot_silent, no_follower..)
string barrier          # the barrier the event concerns, if any
string peer             # the teammate on the other side of a DISAGREEMENT, if any
string error            # a crashed behaviour's exception ("Type: message"), if it left one
