"""`dialog-agent bench WHAT`: the benchmark modules (`dialog_agent.bench.*`)."""
from __future__ import annotations

import importlib

from cli.errors import CliError
from dialog_agent.bench.support import BenchError

# name -> (module, one-line help). Add a line (and a module) to add a bench.
BENCHES: dict[str, tuple[str, str]] = {
    "dialog": ("dialog_agent.bench.dialog", "one dialog turn (NLU + clarifier + state update), p50/p95"),
    "clarifier": ("dialog_agent.bench.clarifier", "one clarification (attribute and CLIP clarifiers)"),
    "data": ("dialog_agent.bench.data", "NLU dataset generation throughput (65,000+ samples in < 60 s)"),
    "nlu": ("dialog_agent.bench.nlu", "NLU latency p50/p95 (greedy, beam 4) + throughput vs t5-small/t5-large"),
    "pointing": ("dialog_agent.bench.pointing",
                 "pointing core frames/s (1 core) + mediapipe pipeline frames/s (2 cores)"),
    "serve": ("dialog_agent.bench.serve",
              "dialog-agent serve: turns/s, p50/p95 for 1 and N clients, lost turns, ratio"),
    "speech": ("dialog_agent.bench.speech",
               "spoken requests (espeak-ng voices, speeds, noise): WER, real-time factor, NLU vs typed"),
}


def register(subparsers) -> None:
    parser = subparsers.add_parser("bench", help="benchmarks (latency of a dialog turn, ...)")
    benches = parser.add_subparsers(dest="bench", metavar="WHAT")
    for name, (module_name, help_text) in BENCHES.items():
        module = importlib.import_module(module_name)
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
