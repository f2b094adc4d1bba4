"""`dialog-agent interactive` (as `rasa interactive`): the chat, plus `/correct REPLY` after
a robot reply. Each correction saves the conversation as a story expecting the corrected
reply and, where a meaning gives it, a training example (`dialog_agent/chat/interactive.py`).
"""
from __future__ import annotations

import argparse

from cli import cmd_chat

DEFAULT_CORRECTIONS_DIR = "corrections"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "interactive",
        help="the chat, where /correct REPLY says what the robot should have answered "
        "(saved as a story and a training example)",
        description="Talk to the robot as in chat; after a reply, /correct API_CALL | REPLY "
        "(e.g. /correct carry #cup) saves the conversation as a story file whose last turn "
        "expects the corrected reply, and the corrected request as a training example "
        f"(OUT/corrections.jsonl, the format of data generate) for the next train.",
        epilog=cmd_chat.CHAT_EPILOG,
    )
    cmd_chat.add_chat_arguments(parser)
    parser.add_argument("--out", dest="corrections_dir", metavar="DIR",
                        default=DEFAULT_CORRECTIONS_DIR,
                        help="where corrected stories and corrections.jsonl go "
                        "(default: %(default)s)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from cli.errors import CliError

    out = Path(args.corrections_dir).expanduser()
    if out.exists() and not out.is_dir():
        raise CliError(f"--out {args.corrections_dir}: exists and is not a folder")
    return cmd_chat.run(args)
