"""One robot's BITE as a pure state machine (bite.engine.coordinator.Engine) and its parts.

The names the shells, the simulation and the tests use are here; docs/architecture.md
maps the parts.
"""
from bite.engine.config import (EXPANDING, GAVE_UP_POLICIES, HALTED, IDLE, JOINING,
                                MONITORING, VOTING, EngineConfig, answer_problem,
                                config_problems)
from bite.engine.coordinator import Engine

__all__ = ["EXPANDING", "GAVE_UP_POLICIES", "HALTED", "IDLE", "JOINING", "MONITORING",
           "VOTING", "Engine", "EngineConfig", "answer_problem", "config_problems"]
