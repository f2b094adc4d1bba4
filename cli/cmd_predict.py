"""`dialog-agent predict [--model DIR]`: source lines on stdin -> target lines on stdout (§6).

Exactly one output line per input line, in order. A bad input line or a malformed model
output prints an empty line (keeping the alignment) and a message on stderr naming the line
number; the exit code is then 1. Lines are read in chunks and predicted in batches.
"""
from __future__ import annotations

import sys

from cli.errors import CliError

CHUNK = 64


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "predict",
        help="read 'p | objects | utterance' lines on stdin, write one target line each",
    )
    parser.add_argument("--model", default=None, help="checkpoint directory (default: the embedded model)")
    parser.add_argument("--beams", type=int, default=4, help="beam size (1 = greedy)")
    parser.add_argument("--threads", type=int, default=2, help="torch CPU threads")
    parser.set_defaults(func=run)


def _chunks(stream, size: int):
    chunk = []
    for line in stream:
        chunk.append(line.rstrip("\r\n"))
        if len(chunk) >= size:
            yield chunk
            chunk = []
    if chunk:
        yield chunk


def run(args) -> int:
    if args.beams < 1:
        raise CliError("--beams must be at least 1")
    import torch

    from dialog_agent.nlu.checkpoint import CheckpointError
    from dialog_agent.nlu.t5 import load_nlu

    torch.set_num_threads(args.threads)
    try:
        nlu = load_nlu(args.model)
    except CheckpointError as error:
        raise CliError(str(error)) from None
    failures = 0
    number = 0
    # A single interactive line should not wait for 63 more: flush per chunk, and read
    # line by line when stdin is a terminal.
    size = 1 if sys.stdin.isatty() else CHUNK
    for chunk in _chunks(sys.stdin, size):
        for prediction in nlu.predict_detailed(chunk, num_beams=args.beams):
            number += 1
            if prediction.input_error:
                failures += 1
                print(f"dialog-agent predict: line {number}: {prediction.input_error}", file=sys.stderr)
            elif prediction.malformed:
                failures += 1
                print(f"dialog-agent predict: line {number}: malformed model output "
                      f"{prediction.meaning!r} ({prediction.malformed})", file=sys.stderr)
            sys.stdout.write(prediction.text + "\n")
        sys.stdout.flush()
    return 1 if failures else 0
