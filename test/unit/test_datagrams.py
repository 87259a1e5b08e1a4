"""Team messages as datagrams (bite.team.datagrams): every frame fits one MTU, a message
comes back whole from its frames in any order and with duplicates, and what is not a bite
frame is refused by name, never raised."""
import random

import pytest
from hypothesis import given, strategies as st

from bite.team.datagrams import (HEADER, MAX_FRAME, MAX_MESSAGE, MAX_PART, Reassembly,
                                 TooLarge, frames)


@given(payload=st.binary(max_size=5 * MAX_PART + 7), number=st.integers(0, 2**40),
       seed=st.integers(0, 1000))
def test_a_message_comes_back_whole_from_its_frames_in_any_order(payload, number, seed):
    parts = frames(number, payload)
    assert all(len(part) <= MAX_FRAME for part in parts)
    shuffled = parts + random.Random(seed).sample(parts, k=len(parts) // 2)   # duplicates
    random.Random(seed).shuffle(shuffled)
    book = Reassembly()
    whole = []
    for part in shuffled:
        payload_out, refusal = book.take(("10.0.0.1", 7411), part, 0.0)
        assert refusal is None
        if payload_out is not None:
            whole.append(payload_out)
    assert whole[0] == payload
    # a duplicate after the message came whole starts a new partial, which never completes
    # unless every frame comes again: at most one spurious copy, never a corrupt one
    assert all(w == payload for w in whole)


def test_a_message_no_frames_carry_is_refused_at_the_sender():
    assert len(frames(1, b"x" * MAX_MESSAGE)) == MAX_MESSAGE // MAX_PART
    with pytest.raises(TooLarge, match="larger than"):
        frames(1, b"x" * (MAX_MESSAGE + 1))


def test_frames_of_two_sources_with_one_number_do_not_mix():
    a, b = frames(5, b"a" * (MAX_PART + 1)), frames(5, b"b" * (MAX_PART + 1))
    book = Reassembly()
    assert book.take("A", a[0], 0.0) == (None, None)
    assert book.take("B", b[1], 0.0) == (None, None)
    assert book.take("A", a[1], 0.0) == (b"a" * (MAX_PART + 1), None)
    assert book.take("B", b[0], 0.0) == (b"b" * (MAX_PART + 1), None)


@pytest.mark.parametrize("frame, cause", [
    (b"", "foreign"),
    (b"hello, this is not bite", "foreign"),
    (HEADER.pack(b"BT", 9, 1, 0, 1), "malformed"),          # a version this node lacks
    (HEADER.pack(b"BT", 1, 1, 3, 2), "malformed"),          # index beyond the count
    (HEADER.pack(b"BT", 1, 1, 0, 0), "malformed"),          # no frames at all
    (HEADER.pack(b"BT", 1, 1, 0, 65), "malformed"),         # more than a message may have
])
def test_what_is_not_a_bite_frame_is_refused_by_name(frame, cause):
    assert Reassembly().take("A", frame, 0.0) == (None, cause)


def test_a_frame_count_that_changes_within_a_message_is_refused():
    book = Reassembly()
    assert book.take("A", HEADER.pack(b"BT", 1, 7, 0, 2) + b"x", 0.0) == (None, None)
    assert book.take("A", HEADER.pack(b"BT", 1, 7, 1, 3) + b"y", 0.0) == (None, "malformed")
    assert book.pending() == 0


def test_lost_frames_hold_no_memory_for_ever():
    book = Reassembly(keep=4, patience=5.0)
    for number in range(10):
        book.take("A", frames(number, b"z" * (MAX_PART + 1))[0], float(number) / 10)
    assert book.pending() <= 4
    book.take("A", frames(99, b"z" * (MAX_PART + 1))[0], 60.0)   # long after
    assert book.pending() == 1
