"""The benchmark's CPU accounting (bench/cpu.py): which process is which kind, and the
CPU of a window from the samples around it. The control groups themselves need root and
a running scenario; `make bench` exercises them."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
import cpu  # noqa: E402


def test_kinds_of_the_processes_of_a_scenario():
    devel = "/ws/devel/lib/bite"
    assert cpu.kind_of(["python3", f"{devel}/BITE.py", "bite", "robot1", "robot1,robot2"]) \
        == "BITE.py"
    assert cpu.kind_of(["python3", f"{devel}/KnowledgeBase.py", "robot1"]) == \
        "KnowledgeBase.py"
    assert cpu.kind_of(["python3", f"{devel}/BehaviorLauncher.py", "robot1", "--standby",
                        "standby_1"]) == "behaviour process"
    assert cpu.kind_of(["/usr/bin/python3", "/usr/bin/rosmaster", "--core"]) == "rosmaster"
    assert cpu.kind_of(["python3", "/x/bench/exchange.py", "peer", "robot1", "8"]) == \
        "exchange peer"
    assert cpu.kind_of(["python3", "/x/bench/bench.py", "probe-team", "8"]) is None
    assert cpu.kind_of(["sleep", "10"]) is None


def test_a_window_is_read_from_the_samples_around_it():
    rows = [(0.0, {"BITE.py": 1.0}), (1.0, {"BITE.py": 1.5}),
            (2.0, {"BITE.py": 2.5, "Vote.py": 0.25}), (3.0, {"BITE.py": 4.0, "Vote.py": 0.5})]
    assert cpu.window(rows, 1.2, 1.8) == {"BITE.py": 1.0, "Vote.py": 0.25}
    assert cpu.window(rows, 1.0, 3.0) == {"BITE.py": 2.5, "Vote.py": 0.5}
    assert cpu.window(rows, -1.0, 1.0) is None          # no sample before it
    assert cpu.window(rows, 2.5, 3.5) is None           # none after it


def test_per_transition_figures_are_medians():
    windows = [{"BITE.py": 0.010, "Vote.py": 0.001}, {"BITE.py": 0.012},
               {"BITE.py": 0.500, "Vote.py": 0.002}]          # one met a start-up
    figures = cpu.per_transition(windows)
    assert figures["transitions"] == 3
    assert figures["total_ms_p50"] == 12.0
    assert figures["by_kind_ms_p50"] == {"BITE.py": 12.0, "Vote.py": 1.0}
    assert cpu.per_transition([]) == {}
