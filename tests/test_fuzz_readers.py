"""Seeded fuzzing of every reader (a short run; python -m tools.fuzz readers runs 10,000 each):
no input gives a traceback, a timeout or a multi-line/oversized error; predict keeps one
output line per input line and writes only grammatical targets; accepted scenes are drawn,
accepted stories run, every numeric flag is refused outside its range, the default model's
directory (config, card, weights, special files) and the store's rows and pages are mutated."""
from pathlib import Path

import pytest

from tools.fuzz import readers as fuzzing
from tools.fuzz.tally import table

STORIES = Path(__file__).resolve().parents[1] / "stories"


@pytest.fixture(autouse=True)
def _mutate_the_checkouts_stories(monkeypatch):
    monkeypatch.setenv(fuzzing.STORIES_DIR_ENV, str(STORIES))


@pytest.mark.parametrize("reader, count", [
    ("stories", 120),
    ("scenes", 200),
    ("models", 25),
    ("predict", 48),
    ("flags", 150),
    ("wavs", 300),
    ("minilm", 60),
    ("store", 150),
])
def test_fuzzed_inputs_are_accepted_or_refused_in_one_line(reader, count):
    tally = fuzzing.READERS[reader](count, seed=1)
    assert tally.inputs == count
    assert tally.clean, table([tally]) + "\n" + "\n".join(tally.examples)
    assert tally.accepted and tally.refused  # both paths were taken


def test_the_mutations_are_seeded():
    assert fuzzing.fuzz_lines(30, seed=4) == fuzzing.fuzz_lines(30, seed=4)
    assert fuzzing.fuzz_lines(30, seed=4) != fuzzing.fuzz_lines(30, seed=5)


def test_the_one_entry_point_runs_a_reader_in_a_child_and_prints_the_table(capsys):
    from tools.fuzz.__main__ import main

    assert main(["flags", "--count", "40", "--seed", "3"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].split()[:7] == ["reader", "inputs", "accepted", "refused", "tracebacks",
                                  "signals", "timeouts"]
    assert out[1].split()[:2] == ["flags", "40"]


def test_the_entry_point_refuses_an_unknown_target(capsys):
    from tools.fuzz.__main__ import main

    with pytest.raises(SystemExit) as stop:
        main(["sceens"])
    assert stop.value.code == 2 and "unknown TARGET 'sceens'" in capsys.readouterr().err
