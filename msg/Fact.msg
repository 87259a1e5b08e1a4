# One version of one fact: the key, its value, who wrote it and its Lamport clock.
# (origin, clock) identifies the version on every robot.
string key
string value
string origin
uint64 clock
