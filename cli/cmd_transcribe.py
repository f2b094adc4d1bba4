"""`dialog-agent transcribe FILE.wav...`: what the recognizer hears in each recording.

One line per file on stdout (the words, or an empty line when nothing was heard, with the
"did not catch that" sentence on stderr; words heard but less sure than `--min-confidence`
are printed too, with a "not sure" line on stderr), so the output pipes into `predict` after a
`p | objects |` prefix. A file that is not a usable WAV is one line on stderr; the others
are still transcribed, and the exit code is 1.
"""
from __future__ import annotations

import argparse
import sys

from cli.domain_option import add_domain_option, load_domain_option
from cli.errors import CliError
from dialog_agent.speech.confidence_flag import add_confidence_option
from dialog_agent.speech.defaults import MIN_CONFIDENCE


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "transcribe", help="speech recognition of WAV files (any rate/channels), one line each",
        description="Transcribe WAV recordings with the offline recognizer and the domain "
        "language model (built on first use and cached).")
    parser.add_argument("files", nargs="+", metavar="FILE.wav")
    parser.add_argument("--labels", default="", metavar="A, B",
                        help="object labels in view (comma-separated): words the recognizer "
                        "must know, as the perception would report them")
    add_domain_option(parser)  # whose language model and object names are heard
    parser.add_argument("--names", action="store_true", help="prefix each line with FILE: ")
    parser.add_argument("--answer", action="store_true",
                        help="hear the recordings as answers to a question of the robot "
                        "(\"yes\", \"the green one\"): the answer language model, as the chat "
                        "and the service do while a question is open")
    add_confidence_option(parser, MIN_CONFIDENCE)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import prompts
    from dialog_agent.speech.asr import Recognizer
    from dialog_agent.speech.audio import read_wav
    from dialog_agent.speech.errors import SpeechError, SpeechUnavailable
    from dialog_agent.speech.heard_line import unsure_heard

    def announce() -> None:
        print(prompts.sentence("speech", "building_lm"), file=sys.stderr)

    domain = load_domain_option(args.domain)
    try:
        recognizer = Recognizer(announce=announce, domain=domain, min_confidence=args.min_confidence)
    except SpeechUnavailable as error:
        raise CliError(str(error)) from None
    recognizer.add_labels(label for label in args.labels.split(",") if label.strip())
    code = 0
    for name in args.files:
        try:
            transcript = recognizer.transcribe(read_wav(name), answering=args.answer)
        except SpeechError as error:
            print(f"dialog-agent transcribe: error: {error}", file=sys.stderr)
            code = 1
            continue
        if not transcript.heard:
            print(f"{name}: {prompts.sentence('speech', 'not_caught')}", file=sys.stderr)
        elif transcript.unsure:
            print(f"{name}: " + unsure_heard(transcript.text, transcript.confidence), file=sys.stderr)
        print(f"{name}: {transcript.text}" if args.names else transcript.text, flush=True)
    return code
