# One stack event of one robot, published on <robot>/bite/events.
# kind: START, STOP, DECISION, FAILURE, DISAGREEMENT, HALT, MASTER_LOST, MASTER_BACK.
time stamp
string robot
string kind
string node
string behavior
string[] team
string params
string entry            # the stack entry's identity
string detail           # free text: the decision's barrier, the failure's cause
