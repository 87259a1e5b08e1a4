"""bite.team.asklater: a want that lasts is asked about after a doubling wait, and a want that
ends starts the count over."""
import pytest

from bite.team.asklater import AskLater


def asked_at(schedule, wants):
    """The times (one a second) at which `schedule` said ask, for the wants given."""
    return [now for now, wanted in enumerate(wants) if schedule.due(float(now), wanted)]


def test_a_lasting_want_is_asked_about_after_waits_that_double_up_to_the_most():
    assert asked_at(AskLater(2.0, 8.0), [True] * 40) == [2, 6, 14, 22, 30, 38]


def test_nothing_is_asked_without_a_want():
    assert asked_at(AskLater(1.0, 4.0), [False] * 10) == []


def test_a_want_that_ends_starts_the_wait_over():
    wants = [True] * 7 + [False] + [True] * 4
    assert asked_at(AskLater(2.0, 30.0), wants) == [2, 6, 10]


def test_an_impossible_schedule_is_refused():
    with pytest.raises(ValueError):
        AskLater(5.0, 1.0)
