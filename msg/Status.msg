# A robot's current stack and what it waits for (latched on <robot>/bite/status).
time stamp
string robot
string phase            # EXPANDING, VOTING, MONITORING, HALTED
StackEntry[] stack
string barrier
string[] waiting_for
string[] failed
