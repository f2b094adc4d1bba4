"""Fuzz every reader with many seeded inputs and print a table (issue 14, item 5).

    nice -n 5 python scripts/fuzz_readers.py [--count 10000] [--seed 0] [--readers predict,stories,scenes,models,wavs]

Per reader: inputs, accepted, refused with a one-line error, tracebacks, ungrammatical
outputs (predict), misaligned output (predict: one line out per line in), bad messages
(multi-line or oversized), and the slowest input in seconds (predict: the whole run). The
exit code is 1 when any reader has a traceback, an ungrammatical or misaligned output, or a
bad message. Predict goes through `dialog-agent predict` in-process with `--threads 1`.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from cli.fuzzing import READERS, STORIES_DIR_ENV, table

# mutate the checkout's stories unless told otherwise
os.environ.setdefault(STORIES_DIR_ENV, str(Path(__file__).resolve().parents[1] / "stories"))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=10_000, help="inputs per reader")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--readers", default=",".join(READERS), help="comma-separated subset")
    args = parser.parse_args(argv)
    names = [name.strip() for name in args.readers.split(",") if name.strip()]
    unknown = [name for name in names if name not in READERS]
    if unknown or args.count < 1:
        parser.error(f"unknown reader {unknown[0]!r}" if unknown else "--count must be at least 1")
    tallies = []
    for name in names:
        start = time.perf_counter()
        tally = READERS[name](args.count, seed=args.seed)
        tallies.append(tally)
        print(f"{name}: {tally.inputs} inputs in {time.perf_counter() - start:.0f} s", file=sys.stderr)
        for example in tally.examples:
            print(f"  {example}", file=sys.stderr)
    print(table(tallies))
    return 0 if all(t.clean for t in tallies) else 1


if __name__ == "__main__":
    sys.exit(main())
