"""The one way to run the fuzzers and the store's fault run from a checkout.

    nice -n 5 python -m tools.fuzz TARGET [TARGET ...] [--count N] [--seed S] [--model embedded|DIR]

TARGET is a reader (predict, stories, scenes, models: the scratch T5's directory, minilm:
the default model's directory, flags, store: store rows and pages), `readers` (all of them),
`chat` (the chat's input; --model puts the real NLU behind it) or `store-faults` (kill -9,
locks, corruption with real chat processes; --count is the number of kill rounds). Each
reader runs in a child process, so a signal that kills it (a segfault) is counted too; the
table shows per reader the inputs, accepted, refused, tracebacks, signals, timeouts, bad
messages and the slowest input. Exit 1 when anything is not clean.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tools.fuzz.tally import FuzzTally, table

ROOT = Path(__file__).resolve().parents[2]
READER_NAMES = ("predict", "stories", "scenes", "models", "minilm", "flags", "store")
TARGETS = ("readers", *READER_NAMES, "chat", "store-faults")


def _readers():
    from tools.fuzz.readers import READERS, STORIES_DIR_ENV

    os.environ.setdefault(STORIES_DIR_ENV, str(ROOT / "stories"))  # mutate the checkout's stories
    return READERS


def _worker(name: str, count: int, seed: int) -> int:
    """Run one reader in this (child) process and print its tally as JSON."""
    tally = _readers()[name](count, seed=seed)
    print(json.dumps(tally.as_dict()))
    return 0


def _run_reader(name: str, count: int, seed: int) -> FuzzTally:
    """One reader in a child process; a child killed by a signal is counted as one."""
    with tempfile.TemporaryFile("w+") as out:
        done = subprocess.run([sys.executable, "-m", "tools.fuzz", "--worker", name,
                               "--count", str(count), "--seed", str(seed)],
                              stdout=out, cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)))
        out.seek(0)
        lines = out.read().strip().splitlines()
    if done.returncode < 0:
        tally = FuzzTally(name, signals=1)
        tally.fail("signal", signal.Signals(-done.returncode).name)
        return tally
    if done.returncode != 0 or not lines:
        tally = FuzzTally(name, tracebacks=1)
        tally.fail("worker failed", f"exit {done.returncode}")
        return tally
    return FuzzTally(**json.loads(lines[-1]))


def _run_chat(count: int, seed: int, model: str | None) -> int:
    from tools.fuzz.chat import fuzz

    nlu = None
    if model:
        import torch

        from dialog_agent.nlu.loading import load_nlu

        torch.set_num_threads(1)
        nlu = load_nlu() if model == "embedded" else load_nlu(model)
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        report = fuzz(count, seed, Path(folder), nlu=nlu)
    print(f"chat fuzz seed {seed}, {model or 'stand-in'} NLU: {report.inputs} inputs "
          f"({report.commands} commands, {report.utterances} utterances) in "
          f"{time.perf_counter() - started:.1f} s: {len(report.findings)} findings "
          "(tracebacks, 'Something went wrong', long messages, control characters)")
    for finding in report.findings[:10]:
        print("  " + finding.strip().splitlines()[0][:200])
    return 1 if report.findings else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.fuzz", description=__doc__.splitlines()[0])
    parser.add_argument("targets", nargs="*", metavar="TARGET",
                        help=f"one or more of {', '.join(TARGETS)}")
    parser.add_argument("--count", type=int, default=10_000, help="inputs per reader (default 10000)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--model", help="chat only: 'embedded' or a model directory (the real NLU)")
    parser.add_argument("--worker", choices=READER_NAMES, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.count < 1:
        parser.error("--count must be at least 1")
    if args.worker:
        return _worker(args.worker, args.count, args.seed)
    unknown = [target for target in args.targets if target not in TARGETS]
    if unknown or not args.targets:
        parser.error(f"unknown TARGET {unknown[0]!r}; expected one of {', '.join(TARGETS)}"
                     if unknown else f"name at least one TARGET of {', '.join(TARGETS)}")
    code, tallies = 0, []
    for target in args.targets:
        if target == "chat":
            code |= _run_chat(args.count, args.seed, args.model)
        elif target == "store-faults":
            from tools.faults.run import run_faults

            code |= run_faults(args.count, args.seed)
        else:
            for name in READER_NAMES if target == "readers" else (target,):
                start = time.perf_counter()
                tally = _run_reader(name, args.count, args.seed)
                tallies.append(tally)
                print(f"{name}: {tally.inputs} inputs in {time.perf_counter() - start:.0f} s",
                      file=sys.stderr)
                for example in tally.examples:
                    print(f"  {example}", file=sys.stderr)
    if tallies:
        print(table(tallies))
        code |= 0 if all(t.clean for t in tallies) else 1
    return code


if __name__ == "__main__":
    sys.exit(main())
