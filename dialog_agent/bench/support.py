"""What every bench module shares: its user-error type and its `main()`.

A bench is `add_arguments(parser)` + `run(args) -> int`; `dialog-agent bench NAME`,
`python -m dialog_agent.bench.NAME` and `python scripts/bench_NAME.py` all call them, and all
turn a `BenchError` (a bad option, scene or model directory) into one line on stderr and exit
code 2, never a traceback.
"""
from __future__ import annotations

import argparse
import sys
from typing import Callable, Sequence


class BenchError(ValueError):
    """A user error in a bench run: printed as one line, exit code 2."""


def script_main(name: str, description: str, add_arguments: Callable[[argparse.ArgumentParser], None],
                run: Callable[[argparse.Namespace], int], argv: Sequence[str] | None = None) -> int:
    """The `main()` of a bench run on its own (as a module or a script)."""
    parser = argparse.ArgumentParser(prog=name, description=description)
    add_arguments(parser)
    try:
        return run(parser.parse_args(argv))
    except BenchError as error:
        print(f"{name}: error: {error}", file=sys.stderr)
        return 2
