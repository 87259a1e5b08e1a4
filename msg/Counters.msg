# Team-channel traffic of one node of one robot, by message kind (sent and received),
# and messages dropped, by cause. Published on <robot>/bite/counters.
time stamp
string robot
string node
string[] sent_kinds
uint64[] sent
string[] received_kinds
uint64[] received
string[] dropped_causes
uint64[] dropped
