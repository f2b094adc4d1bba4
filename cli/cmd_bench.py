"""`dialog-agent bench WHAT`: the benchmark modules of `dialog_agent.bench`, one entry each."""
from __future__ import annotations

import importlib

from cli.errors import CliError
from dialog_agent.bench import BENCHES
from dialog_agent.bench.support import BenchError


def register(subparsers) -> None:
    parser = subparsers.add_parser("bench", help="benchmarks (latency of a dialog turn, ...)")
    benches = parser.add_subparsers(dest="bench", metavar="WHAT")
    for name, help_text in BENCHES.items():
        module = importlib.import_module(f"dialog_agent.bench.{name}")
        sub = benches.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(sub)
        sub.set_defaults(func=_runner(module))
    parser.set_defaults(func=lambda args: (parser.print_help(), 2)[1])


def _runner(module):
    def run(args) -> int:
        try:
            return module.run(args)
        except BenchError as error:
            raise CliError(str(error)) from None

    return run
