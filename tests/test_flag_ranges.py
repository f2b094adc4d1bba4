"""Every numeric flag of every command has a range that argparse enforces (issue 19 item 2):
`--threads 0` used to be a traceback, `--threads 100000` a segfault and `--beams 100000`
8 GB and no answer. A value outside is exit 2 with the flag and its range named, one error
line, no traceback; the loop below walks the real parser, so a new flag without a range
fails here."""
from __future__ import annotations

import argparse
import math
import os

import pytest

from cli.main import build_parser, main
from dialog_agent.flag_ranges import MAX_BEAMS, Ranged, float_in, int_in
from tools.fuzz.flags import numeric_options


def _outside(kind: Ranged) -> list[str]:
    """Values just outside the range, and ones no range holds."""
    below = kind.lo if kind.above else kind.lo - (1 if kind.kind is int else 0.5)
    return [str(below), str(kind.hi + 1), "nan", "inf", "-1e999", "x", "1e400" if kind.kind is float else "99999999999999999999"]


def test_the_parser_has_numeric_options_in_every_kind_of_command():
    commands = {path[0] for path, _, _ in numeric_options()}
    assert {"chat", "predict", "eval", "test", "train", "data", "bench", "point", "eval-pointing"} <= commands


@pytest.mark.parametrize("path, flag, kind", numeric_options(), ids=lambda v: str(v) if isinstance(v, str) else None)
def test_every_numeric_option_refuses_values_outside_its_range(path, flag, kind, capsys):
    assert isinstance(kind, Ranged), f"{' '.join(path)} {flag} has no range (use dialog_agent.flag_ranges)"
    assert math.isfinite(kind.hi) and kind.lo <= kind.hi
    for value in _outside(kind):
        with pytest.raises(SystemExit) as stop:
            main([*path, f"{flag}={value}"])
        assert stop.value.code == 2, (path, flag, value)
        err = capsys.readouterr().err
        last = err.strip().splitlines()[-1]
        assert f"argument {flag}" in last and kind.describe() in last, last
        assert "Traceback" not in err


@pytest.mark.parametrize("command", [["predict"], ["chat"], ["test"], ["eval", "--data", "d.jsonl"]])
@pytest.mark.parametrize("threads", ["0", "-1", "100000"])
def test_threads_outside_the_cores_there_are_are_refused(command, threads, capsys):
    with pytest.raises(SystemExit) as stop:
        main([*command, "--threads", threads])
    assert stop.value.code == 2
    assert f"--threads: expected an integer in 1..{os.cpu_count()}, got '{threads}'" in capsys.readouterr().err


@pytest.mark.parametrize("command", [["predict"], ["eval", "--data", "d.jsonl"], ["bench", "dialog"]])
def test_a_huge_beam_is_refused_before_any_model_loads(command, capsys):
    with pytest.raises(SystemExit) as stop:
        main([*command, "--beams", "100000"])
    assert stop.value.code == 2
    assert f"--beams: expected an integer in 1..{MAX_BEAMS}, got '100000'" in capsys.readouterr().err


def test_values_inside_the_range_are_parsed():
    args = build_parser().parse_args(["predict", "--threads", "1", "--beams", str(MAX_BEAMS)])
    assert (args.threads, args.beams) == (1, MAX_BEAMS)
    assert build_parser().parse_args(["chat", "--pointing-window", "0.5"]).pointing_window == 0.5
    assert int_in(0, 3)(" 3 ") == 3 and float_in(0, 1)("1") == 1.0


def test_a_float_range_refuses_its_open_end_and_non_finite_numbers():
    positive = float_in(0, 10, above=True)
    for text in ("0", "-0.0", "nan", "inf", "10.5"):
        with pytest.raises(argparse.ArgumentTypeError, match=r"expected a number in \(0, 10\]"):
            positive(text)
