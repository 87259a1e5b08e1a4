"""N robots in one process on a virtual clock and a faulty, seeded network: the simulation
(`simulation`), the behaviour processes it hosts (`host`), its links (`links`) and the
faults a team must heal from (`faults`)."""
