"""The benchmarks, one module each: `dialog-agent bench NAME` runs `dialog_agent.bench.NAME`.

Each module exposes `add_arguments(parser)`, `run(args) -> int` and `main(argv)`, and raises
`support.BenchError` for user errors; it imports heavy libraries inside `run`, so listing the
benches stays fast. They ship with the package, so they work in a non-editable install too.
"""
from __future__ import annotations

# module name in dialog_agent.bench -> one-line help. Add a line (and a module) to add a bench.
BENCHES: dict[str, str] = {
    "dialog": "one dialog turn (NLU + clarifier + state update), p50/p95",
    "clarifier": "one clarification (attribute and CLIP clarifiers)",
    "data": "NLU dataset generation throughput (65,000+ samples in < 60 s)",
    "nlu": "NLU latency p50/p95 (greedy, beam 4) + throughput vs t5-small/t5-large",
    "pointing": "pointing core frames/s (1 core) + mediapipe pipeline frames/s (2 cores)",
}
