"""The `dialog-agent` command: one entry point, one module per subcommand.

Each `cli/cmd_*.py` module exposes `register(subparsers)` which adds its parser and sets
`func` (called with the parsed args, returning an exit code). Modules import heavy
libraries (torch, transformers) inside their handlers so that `--help` stays fast.
A user error is raised as `CliError` and printed as one line, never as a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import Sequence

from cli.errors import CliError
from dialog_agent import __version__

# Order here is the order in `dialog-agent --help`.
COMMAND_MODULES = (
    "cli.cmd_chat",
    "cli.cmd_interactive",
    "cli.cmd_conversations",
    "cli.cmd_data",
    "cli.cmd_train",
    "cli.cmd_eval",
    "cli.cmd_predict",
    "cli.cmd_test",
    "cli.cmd_serve",
    "cli.cmd_bench",
    "cli.cmd_point",
    "cli.cmd_demo_video",
    "cli.cmd_eval_pointing",
    "cli.cmd_transcribe",
    "cli.cmd_speak",
)


def command_name(module: str) -> str:
    """The subcommand a module registers: `cli.cmd_eval_pointing` -> `eval-pointing`."""
    return module.removeprefix("cli.cmd_").replace("_", "-")


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser of every subcommand, or only of the one `argv` names: a command pays only
    for the imports of its own module (`predict` needs none of the chat's or the data
    generator's), which is most of a cold start after torch."""
    parser = argparse.ArgumentParser(
        prog="dialog-agent",
        description="Task-oriented multimodal robot dialog with pointing gestures.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    first = next(iter(argv), None) if argv else None
    chosen = [name for name in COMMAND_MODULES if command_name(name) == first]
    for name in chosen or COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as error:
            if error.name == name:  # subcommand not built (yet): leave it out
                continue
            raise
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except CliError as error:
        print(f"dialog-agent {args.command}: error: {error}", file=sys.stderr)
        return error.exit_code
    except KeyboardInterrupt:
        print(f"dialog-agent {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
