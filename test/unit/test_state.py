"""One robot's engine state as one value (bite.engine.state): a test builds it, prints it
and compares it; the rules keep nothing of their own beside it; the same inputs leave the
same state, whichever hash seed the process runs with; a copy is the same state until it
takes an input of its own."""
import copy
import os
import subprocess
import sys

from bite.engine import Engine
from bite.engine.config import EXPANDING, IDLE, EngineConfig
from bite.engine.state import RobotState
from bite.sim.simulation import Simulation
from bite.team.messages import TeamMsg
from helpers import ROOT, sample_plan

INPUTS = ("start", "on_message", "on_fact", "on_allocate_answer", "on_vote_answer",
          "on_method_error", "on_behavior_exit", "on_tick", "on_abandon")


def recorded_mission(monkeypatch, robot="robot2", robots=3, seed=2):
    """A simulated sample mission, with every input `robot`'s engine took."""
    calls = []
    for name in INPUTS:
        original = getattr(Engine, name)

        def wrapped(self, *args, _original=original, _name=name, **kwargs):
            if self.robot == robot:
                calls.append((_name, args, kwargs))
            return _original(self, *args, **kwargs)
        monkeypatch.setattr(Engine, name, wrapped)
    sim = Simulation(sample_plan(), [f"robot{i}" for i in range(1, robots + 1)], seed=seed)
    assert sim.run(), "the mission finishes"
    monkeypatch.undo()
    return sim.robots[robot].engine, calls


def test_the_same_inputs_leave_the_same_state(monkeypatch):
    engine, calls = recorded_mission(monkeypatch)
    again = Engine(engine.robot, engine.plan, engine.team, engine.config)
    for name, args, kwargs in calls:
        getattr(again, name)(*args, **kwargs)
    assert again.state == engine.state
    assert again.digest() == engine.digest()


def test_a_copy_is_the_same_state_until_it_takes_an_input_of_its_own():
    engine = Engine("robot1", sample_plan(), ["robot1", "robot2"])
    engine.start(0.0)
    twin = copy.deepcopy(engine)
    assert twin.digest() == engine.digest()
    twin.on_message(TeamMsg(sender="robot2", kind="HEARTBEAT", incarnation=1), 0.1)
    assert twin.digest() != engine.digest(), "robot2 heard: another state"
    engine.on_message(TeamMsg(sender="robot2", kind="HEARTBEAT", incarnation=1), 0.1)
    assert twin.digest() == engine.digest()


def test_the_digest_does_not_follow_the_hash_seed():
    code = ("import sys; sys.path[:0] = [sys.argv[1], sys.argv[2]]\n"
            "from helpers import sample_plan\n"
            "from bite.engine import Engine\n"

            "from bite.team.messages import TeamMsg\n"
            "e = Engine('robot1', sample_plan(), ['robot1', 'robot2', 'robot3'])\n"
            "e.start(0.0)\n"
            "e.on_tick(5.0)\n"
            "print(e.digest())\n")
    paths = (os.path.join(ROOT, "src"), os.path.join(ROOT, "test", "unit"))
    seen = {subprocess.run([sys.executable, "-c", code, *paths], check=True, text=True,
                           capture_output=True, env={**os.environ, "PYTHONHASHSEED": seed}
                           ).stdout.strip() for seed in ("1", "2", "3")}
    assert len(seen) == 1, seen


def test_a_state_built_by_hand_is_a_new_engines_and_prints_its_fields():
    team = ["robot1", "robot2", "robot3"]
    built = RobotState.initial("robot2", team, sample_plan(), EngineConfig())
    engine = Engine("robot2", sample_plan(), team)
    assert built == engine.state and built.digest() == engine.digest()
    assert built.phase == IDLE and built.now == 0.0
    engine.start(0.5)
    assert built != engine.state, "started: another state"
    assert engine.state.phase == EXPANDING and engine.state.now == 0.5
    shown = str(engine.state)
    assert shown.startswith("RobotState")
    assert "phase: 'EXPANDING'" in shown and "now: 0.5" in shown
    assert "name: 'robot3'" in shown, "each teammate's record is printed"


def test_the_rules_keep_no_state_of_their_own(monkeypatch):
    """Whatever the engine's rule sets (the Transitions, the TeamInput) hold is the state,
    a part of it, or what is fixed for the run: after a whole mission nothing else."""
    engine, _calls = recorded_mission(monkeypatch)
    state = engine.state
    fixed = {"state": state, "plan": engine.plan, "config": engine.config,
             "steps": engine.steps}
    for rules in (engine.steps, engine.inbox):
        for name, value in vars(rules).items():
            held = fixed[name] if name in fixed else getattr(state, name, None)
            assert held is value, f"{type(rules).__name__}.{name} is not the RobotState's"
