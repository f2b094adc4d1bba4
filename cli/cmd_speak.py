"""`dialog-agent speak TEXT --out FILE.wav`: a request spoken by espeak-ng into a WAV file,
so a recording to try `transcribe` and `chat --audio` on is one command away."""
from __future__ import annotations

import argparse
from pathlib import Path

from cli.errors import CliError


def register(subparsers) -> None:
    from dialog_agent.flag_ranges import int_in
    from dialog_agent.speech.defaults import DEFAULT_VOICE, DEFAULT_WPM

    parser = subparsers.add_parser("speak", help="speak a sentence with espeak-ng into a WAV file")
    parser.add_argument("text", metavar="TEXT")
    parser.add_argument("--out", required=True, metavar="FILE.wav")
    parser.add_argument("--voice", default=DEFAULT_VOICE,
                        help="espeak-ng voice, e.g. en-us, en-us+klatt4, en (default: %(default)s)")
    parser.add_argument("--wpm", type=int_in(80, 450), default=DEFAULT_WPM,
                        help="words per minute, 80-450 (default: %(default)s)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from dialog_agent.speech.audio import encode_wav
    from dialog_agent.speech.errors import SpeechError, SpeechUnavailable
    from dialog_agent.speech.tts import synthesize

    if not args.text.strip():
        raise CliError("TEXT is empty: nothing to say")
    try:
        audio = synthesize(args.text, args.voice, args.wpm)
    except (SpeechError, SpeechUnavailable) as error:
        raise CliError(str(error)) from None
    try:
        Path(args.out).write_bytes(encode_wav(audio))
    except OSError as error:
        raise CliError(f"--out {args.out}: {error.strerror or error}") from None
    return 0
