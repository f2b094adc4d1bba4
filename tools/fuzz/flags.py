"""Fuzz every numeric flag of every command through the real parser (issue 19 item 6).

Each input is one numeric option of one (sub)command with a hostile or edge value: the
range's ends and one past them, 0, -1, 100000, huge and tiny numbers, nan/inf, other
digit systems, spaces, hex, underscores, empty text, or a mutated number. An input is
accepted when the parser takes it (the value then has to lie inside the option's range),
or refused with exit 2 and the flag and its range named in one line; anything else (a
traceback, a range-less message, a value out of range let through) is a failure. One
accepted `predict --threads/--beams` in `run_every` is also run for real in a child process,
so a value that crashes (a signal), hangs or fails the run is counted too.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import random
import subprocess
import sys
from pathlib import Path
from typing import Any, Iterator

from tools.fuzz.mutations import mutate_text
from tools.fuzz.tally import FuzzTally, InputTimeout, KilledBySignal, judge

ROOT = Path(__file__).resolve().parents[2]
RUN_TIMEOUT_S = 300


def commands(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()) -> Iterator[tuple[tuple[str, ...], argparse.ArgumentParser]]:
    """(command path, parser) for every command and subcommand."""
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from commands(sub, path + (name,))


def numeric_options(parser: argparse.ArgumentParser | None = None) -> list[tuple[tuple[str, ...], str, Any]]:
    """(command path, flag, argparse type) of every option that takes a number."""
    from cli.main import build_parser
    from dialog_agent.flag_ranges import Ranged

    found = []
    for path, sub in commands(parser or build_parser()):
        for action in sub._actions:
            if isinstance(action.type, Ranged) or action.type in (int, float):
                name = action.option_strings[-1] if action.option_strings else action.dest
                found.append((path, name, action.type))
    return found


def required_filler(parser: argparse.ArgumentParser) -> list[str]:
    """Dummy values for the parser's required options and positionals, so a parse that
    fails fails because of the fuzzed value."""
    argv: list[str] = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) or not action.required:
            continue
        if action.option_strings:
            argv += [action.option_strings[0], "x"]
        elif action.nargs not in ("?", "*"):
            argv.append("x")
    return argv


def hostile_values(rng: random.Random, kind: Any) -> str:
    lo = getattr(kind, "lo", 0)
    hi = getattr(kind, "hi", 10)
    pick = rng.choice([
        lo, hi, lo - 1, hi + 1, 0, -1, 1, 2, 100_000, 10**9, 10**30, -10**30, 2**31, 2**63,
        "nan", "-nan", "inf", "-inf", "Infinity", "1e308", "1e-308", "-0", "0.5", "1.5", "1e3",
        "0x10", "1_000", " 3 ", "", " ", "３", "٣", "²", "Ⅷ", "+4", "--1", "1,5", "4.", ".5",
        "9" * 5000, "true", "none", "\x00", "\u202e1",
    ])
    text = str(pick)
    if rng.random() < 0.2:
        text = mutate_text(rng, text, 200)
    return text


class FlagError(Exception):
    """The parser refused the value (exit 2); the message is its last stderr line."""


class RangeLeak(Exception):
    """The parser accepted a value outside the option's range."""


def _parse(parser: argparse.ArgumentParser, argv: list[str]) -> argparse.Namespace:
    errors = io.StringIO()
    with contextlib.redirect_stderr(errors), contextlib.redirect_stdout(io.StringIO()):
        try:
            return parser.parse_args(argv)
        except SystemExit as stop:
            lines = errors.getvalue().strip().splitlines()
            if stop.code != 2 or not lines:
                raise RuntimeError(f"exit {stop.code}: {errors.getvalue()[-300:]!r}") from None
            raise FlagError(lines[-1]) from None


def _in_range(kind: Any, value: Any) -> bool:
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return False
    if isinstance(value, float) and not math.isfinite(value):
        return False
    lo, hi = getattr(kind, "lo", -math.inf), getattr(kind, "hi", math.inf)
    return lo <= value <= hi and not (getattr(kind, "above", False) and value == lo)


def run_predict(threads: int, beams: int) -> None:
    """`dialog-agent predict --threads T --beams B` on one line in a child process."""
    try:
        done = subprocess.run([sys.executable, "-m", "cli.main", "predict", "--threads",
                               str(threads), "--beams", str(beams)],
                              input="yes | cup | bring me that cup\n", capture_output=True,
                              text=True, timeout=RUN_TIMEOUT_S, cwd=ROOT,
                              env=dict(os.environ, PYTHONPATH=str(ROOT)))
    except subprocess.TimeoutExpired:
        raise InputTimeout() from None
    if done.returncode < 0:
        raise KilledBySignal(f"signal {-done.returncode} for --threads {threads} --beams {beams}")
    if done.returncode != 0 or not done.stdout.strip():
        raise RuntimeError(f"exit {done.returncode}: {done.stderr.strip()[-200:]!r}")


def fuzz_flags(count: int, seed: int = 0, run_every: int = 1000) -> FuzzTally:
    from cli.main import build_parser

    rng = random.Random(seed)
    parser = build_parser()
    parsers = dict(commands(parser))
    options = numeric_options(parser)
    tally = FuzzTally("flags")
    next_run = run_every  # a short pass (count < run_every) starts no child process
    for n in range(count):
        path, flag, kind = options[n % len(options)] if n < len(options) else rng.choice(options)
        value = hostile_values(rng, kind)
        argv = [*path, *required_filler(parsers[path]), f"{flag}={value}"]

        def parse() -> None:
            args = _parse(parser, argv)
            got = getattr(args, next(a.dest for a in parsers[path]._actions
                                     if flag in a.option_strings or a.dest == flag))
            if not _in_range(kind, got):
                raise RangeLeak(f"{' '.join(path)} {flag}={value!r} gave {got!r}")
            nonlocal next_run
            if path == ("predict",) and flag in ("--threads", "--beams") and n >= next_run:
                next_run += run_every
                run_predict(args.threads, args.beams)

        def named(message: str) -> bool:
            return f"argument {flag}" in message and "expected" in message

        judge(tally, parse, FlagError, argv, 200, check=named, timeout_s=RUN_TIMEOUT_S + 30)
    return tally
