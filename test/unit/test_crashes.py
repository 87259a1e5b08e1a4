"""A behaviour that crashes says why: its note, the loader both import forms reach, the
FAILURE and HALT that carry the exception, and the gave-up policy."""
import os
import subprocess
import sys

import pytest

from bite.team import causes

from bite.behaviors import crashnote
from bite.behaviors.load import FOLDER_PACKAGE, load, registered
from bite.behaviors.crashnote import CrashNote
from bite.engine import Engine, EngineConfig
from bite.team.messages import CallAllocate, EngineEvent, Halt, StartEntry
from helpers import sample_plan

PLAN = sample_plan()
NOTE = CrashNote("ModuleNotFoundError: No module named 'x'", "import", "/tmp/r1-work.log")


def of(actions, kind):
    return [a for a in actions if isinstance(a, kind)]


def running(config):
    engine = Engine("r1", PLAN, ("r1",), config)
    call = of(engine.start(0.0), CallAllocate)[0]
    engine.on_allocate_answer(call.request, "move_to_destination", ("r1",), "", 0.1)
    return engine, engine.stack[-1].ident


def test_a_note_is_taken_once_whole_and_a_missing_one_is_none(tmp_path):
    crashnote.write(str(tmp_path), NOTE, pid=4242)
    assert crashnote.take(str(tmp_path), 4242) == NOTE
    assert crashnote.take(str(tmp_path), 4242) is None, "taken once"
    (tmp_path / "7.crash").write_text("{not json")
    assert crashnote.take(str(tmp_path), 7) is None
    crashnote.write("", NOTE)             # no folder named: nothing, no error


def test_the_summary_is_the_tracebacks_last_line_cut_to_a_sensible_length():
    assert crashnote.summary(KeyError("k")) == "KeyError: 'k'"
    long = crashnote.summary(RuntimeError("x" * 1000))
    assert long.startswith("RuntimeError: xxx") and len(long) == crashnote.LONGEST


def test_the_failure_names_the_exception_and_the_log_then_the_robot_halts_naming_it():
    engine, ident = running(EngineConfig(max_restarts=1))
    first = engine.on_behavior_exit(ident, 1, 1.0, NOTE)
    event = of(first, EngineEvent)[0]
    assert event.cause == causes.BEHAVIOUR_CRASHED and event.error == NOTE.error
    assert event.detail == ("behaviour MoveToDestination crashed at import (exit 1): "
                            "ModuleNotFoundError: No module named 'x'; restart 1 of 1 "
                            "(log: /tmp/r1-work.log)")
    assert of(first, StartEntry) and not of(first, Halt)
    second = engine.on_behavior_exit(ident, 1, 2.0, NOTE)
    gave_up = of(second, EngineEvent)[0]
    assert gave_up.cause == causes.BEHAVIOUR_GAVE_UP and gave_up.error == NOTE.error
    halt = of(second, Halt)[0]
    assert not halt.ok and halt.cause == causes.BEHAVIOUR_GAVE_UP
    assert NOTE.error in halt.reason and "move_to_destination" in halt.reason


def test_with_wait_the_entry_stays_after_giving_up():
    engine, ident = running(EngineConfig(max_restarts=0, on_gave_up="wait"))
    out = engine.on_behavior_exit(ident, 1, 1.0)
    assert not of(out, Halt) and not of(out, StartEntry)
    assert of(out, EngineEvent)[0].detail == \
        "behaviour MoveToDestination crashed (exit 1); gave up after 0 restarts"
    assert ident in engine.running


def test_an_unknown_gave_up_policy_is_refused_with_the_choices():
    with pytest.raises(ValueError, match="on_gave_up must be one of halt, wait"):
        EngineConfig(on_gave_up="retry")


@pytest.fixture
def folder(tmp_path):
    """A launcher's folder as a package of the original's style has it, after 2to3."""
    (tmp_path / "BehaviorBase.py").write_text("from bite.behaviorbase import BehaviorBase\n")
    (tmp_path / "absolute.py").write_text(
        "from BehaviorBase import BehaviorBase\nclass A(BehaviorBase):\n    pass\n")
    (tmp_path / "relative.py").write_text(
        "from .BehaviorBase import BehaviorBase\nfrom . import absolute\n"
        "class R(BehaviorBase):\n    pass\n")
    (tmp_path / "BehaviorLauncher.py").write_text(
        "import sys\nBEHAVIORS = {'A': 'absolute:A', 'R': 'relative:R'}\n"
        "sys.exit(launch(BEHAVIORS, sys.argv))\n")
    return tmp_path


def test_both_import_forms_load_and_find_the_same_base_class(folder):
    """In a process of its own: the loader changes sys.modules as the launcher's does."""
    code = ("import sys; sys.path.append(sys.argv[1]);"
            "from bite.behaviors.load import load, registered;"
            "from bite.behaviorbase import BehaviorBase;"
            "table = registered(sys.argv[1] + '/BehaviorLauncher.py');"
            "classes = [load(table, n, sys.argv[1]) for n in ('R', 'A')];"
            "assert all(issubclass(c, BehaviorBase) for c in classes), classes;"
            "import absolute; assert classes[1] is absolute.A;"
            "print(classes[0].__module__)")
    done = subprocess.run([sys.executable, "-c", code, str(folder)], capture_output=True,
                          text=True, env=dict(os.environ, PYTHONPATH=os.pathsep.join(
                              p for p in sys.path if p)))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == f"{FOLDER_PACKAGE}.relative"


def test_the_launchers_table_is_read_without_running_it(folder):
    assert registered(str(folder / "BehaviorLauncher.py")) == {"A": "absolute:A",
                                                              "R": "relative:R"}
    (folder / "Old.py").write_text("BEHAVIORS = dict(A='absolute:A')\n")
    assert registered(str(folder / "Old.py")) is None


def test_a_missing_class_names_the_behaviours_entry(folder):
    sys.path.append(str(folder))
    try:
        with pytest.raises(AttributeError, match="the BEHAVIORS entry of 'B'"):
            load({"B": "absolute:NoSuch"}, "B", str(folder))
    finally:
        sys.path.remove(str(folder))
        sys.modules.pop("absolute", None)
        sys.modules.pop("BehaviorBase", None)


def test_a_robots_new_note_folder_removes_those_of_processes_that_are_gone(tmp_path):
    """A BITE.py killed with SIGKILL cannot remove its folder; the next one does."""
    ended = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                           capture_output=True, text=True, check=True)
    gone = tmp_path / f"{crashnote.PREFIX}robot1-{ended.stdout.strip()}-abc123"
    gone.mkdir()
    (gone / "note").write_text("{}")
    alive = tmp_path / f"{crashnote.PREFIX}robot2-{os.getpid()}-def456"
    alive.mkdir()
    older = tmp_path / f"{crashnote.PREFIX}robot3-0h1w3b5r"   # named before pids were
    older.mkdir()
    made = crashnote.new_folder("robot/1", str(tmp_path))
    assert not gone.exists()
    assert alive.exists() and older.exists()
    assert os.path.basename(made).startswith(f"{crashnote.PREFIX}robot_1-{os.getpid()}-")
