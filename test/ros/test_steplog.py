"""bite.ros.nodes.steplog: BITE.py's log lines of a transition come out as one line per level,
in order, none lost, none held past a decision, a warning or the hold."""
import logging

from bite.ros.nodes.steplog import StepLog

INFO, DEBUG, WARN = logging.INFO, logging.DEBUG, logging.WARNING


def make(debug=False):
    written = []
    log = StepLog("[robot1]", lambda level, line: written.append((level, line)),
                  enabled=lambda level: debug or level >= INFO)
    return log, written


def test_a_line_outside_a_step_is_written_at_once():
    log, written = make()
    log.line(INFO, "HALT (plan finished)", 0.0)
    assert written == [(INFO, "[robot1] HALT (plan finished)")]


def test_the_lines_of_one_step_are_one_line_per_run_of_a_level_in_order():
    log, written = make()
    with log.step():
        log.line(INFO, "STOP a team=[robot1]", 0.0)
        log.line(INFO, "STOP b team=[robot1]", 0.0)
        log.line(WARN, "FAILURE robot2", 0.0)
        log.line(INFO, "START c team=[robot1]", 0.0)
    assert written == [(INFO, "[robot1] STOP a team=[robot1]; STOP b team=[robot1]"),
                       (WARN, "[robot1] FAILURE robot2"),
                       (INFO, "[robot1] START c team=[robot1]")]


def test_lines_at_a_barrier_wait_for_the_decision_and_join_its_line():
    log, written = make()
    with log.step(deciding=lambda: True):      # the entry ended, the robot votes
        log.line(INFO, "STOP a team=[robot1]", 0.0)
    assert written == []
    with log.step(deciding=lambda: True):      # a READY collected: nothing to say
        pass
    assert written == []
    with log.step(deciding=lambda: False):     # the vote's answer
        log.line(DEBUG, "DECISION b team=[robot1]", 0.1)
        log.line(INFO, "START b team=[robot1]", 0.1)
    assert written == [(INFO, "[robot1] STOP a team=[robot1]; START b team=[robot1]")]


def test_debug_lines_are_kept_when_debug_is_on():
    log, written = make(debug=True)
    with log.step():
        log.line(DEBUG, "DECISION b", 0.0)
        log.line(INFO, "START b", 0.0)
    assert written == [(DEBUG, "[robot1] DECISION b"), (INFO, "[robot1] START b")]


def test_a_warning_is_not_held_at_a_barrier():
    log, written = make()
    with log.step(deciding=lambda: True):
        log.line(INFO, "STOP a", 0.0)
        log.line(WARN, "FAILURE robot3", 0.0)
    assert written == [(INFO, "[robot1] STOP a"), (WARN, "[robot1] FAILURE robot3")]
    with log.step(deciding=lambda: True):
        log.line(INFO, "STOP b", 1.0)
    assert written[2:] == []                    # held again: the warning went out


def test_a_long_barrier_shows_its_lines_after_the_hold():
    log, written = make()
    with log.step(deciding=lambda: True):
        log.line(INFO, "STOP a", 10.0)
    log.flush_before(10.0)                      # not older than that yet
    assert written == []
    log.flush_before(10.5)
    assert written == [(INFO, "[robot1] STOP a")]
    log.flush_before(99.0)
    assert len(written) == 1                    # nothing written twice


def test_nested_steps_write_at_the_end_of_the_outermost():
    log, written = make()
    with log.step():
        log.line(INFO, "START a", 0.0)
        with log.step():
            log.line(INFO, "START b", 0.0)
        assert written == []
    assert written == [(INFO, "[robot1] START a; START b")]
