"""`dialog-agent bench WHAT`: the benchmark scripts of `scripts/bench_<what>.py`, one entry each.

Each script module exposes `add_arguments(parser)`, `run(args) -> int` and a `BenchError`
for user errors; it imports heavy libraries inside `run`, so listing the benches stays fast.
The scripts live in the source checkout (`scripts/`), loaded by path: they are tools for
people working on the project, not part of the installed package.
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

from cli.errors import CliError

SCRIPTS_DIR = Path(__file__).resolve().parents[1] / "scripts"

# name -> (script file in scripts/, one-line help). Add a line to add a bench.
BENCHES = {
    "dialog": ("bench_dialog.py", "one dialog turn (NLU + clarifier + state update), p50/p95"),
    "clarifier": ("bench_clarifier.py", "one clarification (attribute and CLIP clarifiers)"),
    "data": ("bench_data.py", "NLU dataset generation throughput (65,000+ samples in < 60 s)"),
    "nlu": ("bench_nlu.py", "NLU latency p50/p95 (greedy, beam 4) + throughput vs t5-small/t5-large"),
    "pointing": ("bench_pointing.py", "pointing core frames/s (1 core) + mediapipe pipeline frames/s (2 cores)"),
}


def _load(script: str):
    path = SCRIPTS_DIR / script
    spec = importlib.util.spec_from_file_location(f"bench_scripts.{path.stem}", path)
    if spec is None or spec.loader is None or not path.is_file():
        return None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def register(subparsers) -> None:
    parser = subparsers.add_parser("bench", help="benchmarks (latency of a dialog turn, ...)")
    benches = parser.add_subparsers(dest="bench", metavar="WHAT")
    for name, (script, help_text) in BENCHES.items():
        module = _load(script)
        if module is None:  # a source checkout without scripts/: leave it out
            continue
        sub = benches.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(sub)
        sub.set_defaults(func=_runner(module))
    parser.set_defaults(func=lambda args: (parser.print_help(), 2)[1])


def _runner(module):
    def run(args) -> int:
        try:
            return module.run(args)
        except module.BenchError as error:
            raise CliError(str(error)) from None

    return run
