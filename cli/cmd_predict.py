"""`dialog-agent predict [--model DIR]`: source lines on stdin -> target lines on stdout (DESIGN §6).

Exactly one output line per input line, in order. A bad input line or a malformed model
output prints an empty line (keeping the alignment) and a message on stderr naming the line
number; the exit code is then 1. The lines available at once are predicted as one batch.
"""
from __future__ import annotations

import os
import sys

from cli.domain_option import add_domain_option, load_domain_option
from cli.errors import CliError
from dialog_agent.flag_ranges import BEAMS, threads
from dialog_agent.nlu.precision import add_precision_flag
from dialog_agent.nlu_io import MAX_SOURCE_CHARS, excerpt
from dialog_agent.paths import MODEL_HELP

CHUNK = 64


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "predict",
        help="read 'p | objects | utterance' lines on stdin, write one target line each",
    )
    parser.add_argument("--model", default=None, metavar="DIR|NAME", help=MODEL_HELP)
    add_domain_option(parser, default_help="the model's own")
    parser.add_argument("--beams", type=BEAMS, default=4, help="beam size (1 = greedy)")
    parser.add_argument("--threads", type=threads(), default=2, help="torch CPU threads")
    add_precision_flag(parser)
    parser.set_defaults(func=run)


def _batches(stream, size: int):
    """Lists of input lines: all complete lines available right now (at most `size`).

    Reading the raw file descriptor means a producer that writes one line and waits for its
    answer gets it at once, while a pipe full of lines is still predicted in batches."""
    try:
        fd = stream.fileno()
    except (AttributeError, OSError, ValueError):
        fd = None
    if fd is None:  # not a real file (tests, embedding): plain line iteration
        lines = [line.rstrip("\r\n") for line in stream]
        for start in range(0, len(lines), size):
            yield lines[start : start + size]
        return
    pending: list[bytes] = []  # the pieces of the unfinished line (joined once it ends)
    size_of_pending = 0
    while True:
        data = os.read(fd, 1 << 16)
        if not data:
            break
        if b"\n" not in data:
            if size_of_pending <= _LINE_BYTES:  # past that, the line is refused: keep no more
                pending.append(data)
                size_of_pending += len(data)
            continue
        first, *complete, rest = data.split(b"\n")
        lines = [_decode(b"".join(pending) + first)] + [_decode(line) for line in complete]
        pending, size_of_pending = [rest], len(rest)
        for start in range(0, len(lines), size):
            yield lines[start : start + size]
    if any(pending):
        yield [_decode(b"".join(pending))]


# Enough bytes of an overlong line for `parse_source` to refuse it as overlong.
_LINE_BYTES = 4 * MAX_SOURCE_CHARS + 4


def _decode(line: bytes) -> str:
    return line[: _LINE_BYTES + 1].decode("utf-8", errors="replace").rstrip("\r")


def run(args) -> int:
    if args.beams < 1:
        raise CliError("--beams must be at least 1")
    import torch

    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.loading import load_nlu

    torch.set_num_threads(args.threads)
    try:
        nlu = load_nlu(args.model, args.encoder_precision, domain=load_domain_option(args.domain)
                       if args.domain is not None else None)
    except CheckpointError as error:
        raise CliError(str(error)) from None
    failures = 0
    number = 0
    for chunk in _batches(sys.stdin, CHUNK):
        for prediction in nlu.predict_detailed(chunk, num_beams=args.beams):
            number += 1
            if prediction.input_error:
                failures += 1
                print(f"dialog-agent predict: line {number}: {prediction.input_error}", file=sys.stderr)
            elif prediction.malformed:
                failures += 1
                print(f"dialog-agent predict: line {number}: malformed model output "
                      f"{excerpt(prediction.raw or '')} ({prediction.malformed})", file=sys.stderr)
            sys.stdout.write(prediction.text + "\n")
        sys.stdout.flush()
    return 1 if failures else 0
