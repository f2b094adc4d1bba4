"""Seeded fuzzing of every reader (a short run; scripts/fuzz_readers.py runs 10,000 each):
no input gives a traceback or a multi-line/oversized error, predict keeps one output line
per input line and writes only grammatical targets."""
from pathlib import Path

import pytest

from cli import fuzzing

STORIES = Path(__file__).resolve().parents[1] / "stories"


@pytest.fixture(autouse=True)
def _mutate_the_checkouts_stories(monkeypatch):
    monkeypatch.setenv(fuzzing.STORIES_DIR_ENV, str(STORIES))


@pytest.mark.parametrize("reader, count", [
    ("stories", 120),
    ("scenes", 200),
    ("models", 25),
    ("predict", 48),
    ("wavs", 300),
])
def test_fuzzed_inputs_are_accepted_or_refused_in_one_line(reader, count):
    tally = fuzzing.READERS[reader](count, seed=1)
    assert tally.inputs == count
    assert tally.clean, fuzzing.table([tally]) + "\n" + "\n".join(tally.examples)
    assert tally.accepted and tally.refused  # both paths were taken


def test_the_mutations_are_seeded():
    assert fuzzing.fuzz_lines(30, seed=4) == fuzzing.fuzz_lines(30, seed=4)
    assert fuzzing.fuzz_lines(30, seed=4) != fuzzing.fuzz_lines(30, seed=5)
