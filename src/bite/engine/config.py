"""The engine's settings, phases and the checks of a method's answer.

EngineConfig holds the timing and policy knobs every part reads; a config that cannot
work is refused when it is made, with what to change. The phases name what the robot is
doing (the status and the heartbeat carry them).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence

EXPANDING = "EXPANDING"
VOTING = "VOTING"
MONITORING = "MONITORING"
HALTED = "HALTED"
IDLE = "IDLE"
JOINING = "JOINING"   # restarted: waiting for the team to take it back (Engine.start)
# Only in heartbeats: the sender halted not ok (an error: a behaviour that gave up, a
# method without an answer). Its teammates go on without it, as without a robot that
# stopped, and do not count it among those that finished the plan (bite.engine.peers).
HALTED_NOT_OK = "HALTED_NOT_OK"


# What a robot does when one of its behaviours crashed once more than max_restarts allows:
# "halt" (not ok, the exception as its reason: the robot cannot do its part, and the team
# goes on without it as without a robot that stopped), or "wait" (the entry stays on the
# stack: its termination conditions, which a parent's behaviour or a teammate may still
# bring about, end it). README, "When a behaviour fails", argues the default.
GAVE_UP_POLICIES = ("halt", "wait")


@dataclass(frozen=True)
class EngineConfig:
    """Timing and policy knobs; seconds on whatever clock the shell feeds in. These are
    the engine's defaults (bite.sim.simulation's); the ROS nodes change two of them, in one place
    (bite.ros.settings.ROS_ENGINE). A config that cannot work raises ValueError."""

    heartbeat_period: float = 0.2
    retry_period: float = 0.2
    failure_timeout: float = 2.0
    max_restarts: int = 2
    on_gave_up: str = "halt"         # a behaviour that gave up: halt the robot, or wait
    remember_barriers: int = 512
    startup_grace: float = 10.0      # a teammate never heard from is failed only after this
    stack_announce_delay: float = 0.1  # from settling to the heartbeat with the new stack

    def __post_init__(self) -> None:
        problems = config_problems(self)
        if problems:
            raise ValueError("; ".join(problems))


def config_problems(config: EngineConfig) -> List[str]:
    """What makes `config` unworkable, each naming the setting and what to do."""
    problems = [f"{name} must be more than 0 s (it is {getattr(config, name)})"
                for name in ("heartbeat_period", "retry_period", "failure_timeout")
                if not getattr(config, name) > 0]
    problems += [f"{name} must not be negative (it is {getattr(config, name)})"
                 for name in ("startup_grace", "stack_announce_delay", "max_restarts")
                 if getattr(config, name) < 0]
    if config.on_gave_up not in GAVE_UP_POLICIES:
        problems.append(f"on_gave_up must be one of {', '.join(GAVE_UP_POLICIES)} (it is "
                        f"'{config.on_gave_up}')")
    if config.remember_barriers < 1:
        problems.append(f"remember_barriers must be at least 1 (it is "
                        f"{config.remember_barriers})")
    if not problems and config.heartbeat_period >= config.failure_timeout / 2:
        # the engine is called at least once a heartbeat period, and a gap of half the
        # failure timeout means that this robot itself did not run (see Engine._advance)
        problems.append(f"heartbeat_period ({config.heartbeat_period} s) must be less than "
                        f"half of failure_timeout ({config.failure_timeout} s): otherwise "
                        "every quiet moment looks like this robot was paused, and "
                        "teammates would not hear it often enough to keep it")
    return problems


def answer_problem(robot: str, node: str, candidates: Sequence[str],
                   asked: Sequence[str] = (), new_team: Optional[Sequence[str]] = None
                   ) -> str:
    """What is wrong with a method's answer for `robot` ("" when nothing is): the node
    must be a candidate, and an allocation's newTeam must hold `robot` and come from the
    team it was asked about."""
    if not node:
        return "the node is empty, though there were candidates"
    if node not in candidates:
        return f"'{node}' is not one of the candidate nodes"
    if new_team is None:
        return ""
    if robot not in new_team:
        return f"newTeam leaves out '{robot}', the robot whose service answered"
    outside = [m for m in new_team if m not in asked]
    if outside:
        return f"newTeam names {outside}, who are not in currentTeam"
    return ""
