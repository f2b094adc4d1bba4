"""What every `scripts/bench_*.py` shares: its user-error type and its `main()`.

A bench is `add_arguments(parser)` + `run(args) -> int`; `dialog-agent bench NAME` and
`python scripts/bench_NAME.py` both call them, and both turn a `BenchError` (a bad option,
scene or model directory) into one line on stderr and exit code 2, never a traceback.
"""
from __future__ import annotations

import argparse
import sys
from typing import Callable, Sequence


class BenchError(ValueError):
    """A user error in a bench run: printed as one line, exit code 2."""


def script_main(name: str, description: str, add_arguments: Callable[[argparse.ArgumentParser], None],
                run: Callable[[argparse.Namespace], int], argv: Sequence[str] | None = None) -> int:
    """The `main()` of a bench script run by path."""
    parser = argparse.ArgumentParser(prog=name, description=description)
    add_arguments(parser)
    try:
        return run(parser.parse_args(argv))
    except BenchError as error:
        print(f"{name}: error: {error}", file=sys.stderr)
        return 2
