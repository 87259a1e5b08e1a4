# One entry <node, team, params> of a robot's stack.
string id
string node
string behavior
string[] team
string params
bool running
