"""Seed sweeps in two parts: the first seeds, which every `make test` runs, and the rest,
which `make test-long` (and CI) adds.

A sweep over 200 seeds finds the rare interleaving; a developer's run needs the common
ones in a couple of minutes. The parts never overlap, so the long run checks each seed
once.
"""
import pytest

LONG = pytest.mark.long


def seed_parts(total: int, quick: int) -> list:
    """Two pytest parameters: range(0, quick), and range(quick, total) marked long."""
    return [pytest.param(range(0, quick), id=f"seeds_0-{quick - 1}"),
            pytest.param(range(quick, total), id=f"seeds_{quick}-{total - 1}", marks=LONG)]


def chunk_starts(total: int, chunk: int, quick: int) -> list:
    """The first seed of each chunk of `chunk` seeds; the chunks from `quick` on long."""
    return [pytest.param(first, marks=() if first < quick else LONG)
            for first in range(0, total, chunk)]
