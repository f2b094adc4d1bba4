"""`--min-confidence`: how sure the recognizer must be of heard words before the robot acts
on them (chat --speech/--audio, transcribe, serve's audio route, bench speech). One flag,
one help text; light (argparse only), so a command line names it without the speech stack."""
from __future__ import annotations

import argparse

from dialog_agent.flag_ranges import float_in


def add_confidence_option(parser: argparse.ArgumentParser, default: float) -> None:
    """Add --min-confidence with `default` (each front end's own, all MIN_CONFIDENCE)."""
    parser.add_argument("--min-confidence", type=float_in(0.0, 1.0), default=default, metavar="P",
                        help="heard words whose posterior probability is below P are asked "
                        "again instead of acted on; 0 acts on everything heard (default: %(default)s)")
