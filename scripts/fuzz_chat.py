"""Long seeded fuzz run of the chat's input (issue 14 item 5): hostile slash commands and
utterances through the real chat session with a stand-in model (tests/chat_fuzzing.py).
Prints the counts and the first findings; exit 1 when there is any.

    PYTHONPATH=. python scripts/fuzz_chat.py [--inputs 10000] [--seed 1]
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from chat_fuzzing import fuzz  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        report = fuzz(args.inputs, args.seed, Path(folder))
    seconds = time.perf_counter() - started
    print(f"chat fuzz seed {args.seed}: {report.inputs} inputs ({report.commands} commands, "
          f"{report.utterances} utterances) in {seconds:.1f} s: {len(report.findings)} findings "
          "(tracebacks, 'Something went wrong', long messages, control characters)")
    for finding in report.findings[:10]:
        print("  " + finding.strip().splitlines()[0][:200])
    return 1 if report.findings else 0


if __name__ == "__main__":
    sys.exit(main())
