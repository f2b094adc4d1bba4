"""Long seeded fuzz run of the chat's input (issue 14 item 5): hostile slash commands and
utterances through the real chat session with a stand-in model (tests/chat_fuzzing.py).
Prints the counts and the first findings; exit 1 when there is any.

    PYTHONPATH=. python scripts/fuzz_chat.py [--inputs 10000] [--seed 1] [--model embedded|DIR]

--model runs the utterances through the real NLU instead (slower: ~20 ms a turn).
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]  # this checkout's package and test helpers

from chat_fuzzing import fuzz  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--model", help="'embedded' or a model directory: the real NLU")
    args = parser.parse_args()
    nlu = None
    if args.model:
        import torch

        from dialog_agent.nlu.loading import load_nlu

        torch.set_num_threads(1)
        nlu = load_nlu() if args.model == "embedded" else load_nlu(args.model)
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        report = fuzz(args.inputs, args.seed, Path(folder), nlu=nlu)
    seconds = time.perf_counter() - started
    print(f"chat fuzz seed {args.seed}, {args.model or 'stand-in'} NLU: {report.inputs} inputs ({report.commands} commands, "
          f"{report.utterances} utterances) in {seconds:.1f} s: {len(report.findings)} findings "
          "(tracebacks, 'Something went wrong', long messages, control characters)")
    for finding in report.findings[:10]:
        print("  " + finding.strip().splitlines()[0][:200])
    return 1 if report.findings else 0


if __name__ == "__main__":
    sys.exit(main())
