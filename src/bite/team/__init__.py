"""What the robots of a team say to each other, shared by the engine, the knowledge base and
both shells: the messages (`messages`), which ones a node accepts (`validate`) and signs
(`auth`), how barriers are named (`barriernames`), what an event is about (`causes`), the
actions a core asks of its shell (`actions`), and the answers and stacks heartbeats carry."""
