# One message on the global team channel (default /bite/team).
# kind: HEARTBEAT, READY, COMMIT, FACT, NACK, DIGEST, ACK.
time stamp
string sender
string kind
uint64 counter          # per-sender counter: orders a sender's messages, defeats replays
string barrier          # READY/COMMIT: the barrier identity (which decision of which entry);
                        # HEARTBEAT: the barrier the sender is at, empty if none
string[] team           # READY: the barrier's members; COMMIT: members whose READY was used;
                        # HEARTBEAT: the members the sender counts, once it declared any
                        # failed (empty: it counts the whole team)
string[] nodes          # READY: candidates the sender found; COMMIT: the candidates the
                        # decision was taken on
string phase            # HEARTBEAT: the sender's phase (EXPANDING, MONITORING, HALTED, ...; HALTED_NOT_OK: halted with an error)
bool catchup            # FACT: versions a restarted knowledge base is caught up with, not
                        # news for the behaviours
Fact[] facts            # READY: sender's condition facts; FACT: the versions sent
string[] recipients     # FACT: robots that should take the versions; NACK: the origin asked
uint64[] seqs           # FACT, DIGEST: per recipient, its channel sequence (DIGEST: the
                        # last one sent); NACK: the sequences asked for again; ACK: per
                        # recipient, the last of its sequences received in order
string[] stack          # HEARTBEAT: the sender's running nodes, bottom first
string[] answers        # HEARTBEAT: the sender's answers at its recent decisions, one
                        # 'barrier@entry@node@member+member' each (bite.team.answers)
string[] heard          # HEARTBEAT: the teammates the sender heard within the failure
                        # timeout, itself first (empty: it hears the whole team)
uint64 incarnation      # which start of the sender's node this is (grows at every start)
uint64[] incarnations   # ACK: per recipient, the start of its knowledge base that the
                        # sequence counts in (0: none heard)
uint8[] tag             # HMAC-SHA256 over the rest, when a team key is set
string via              # READY/COMMIT: the teammate that sent this copy on for a robot that
                        # does not hear the sender (bite.engine.relay); empty: the sender's own
