"""The chat's own errors, and where an internal bug's traceback goes.

`ChatError` is a user error that stops the chat before it starts (a bad scene, a store that
cannot be used): the command line prints its one line. Anything else that escapes a turn is
a bug: the chat says so in one line, keeps going, and writes the traceback to
`error_log_path()` so it is not lost.
"""
from __future__ import annotations

import os
import tempfile
import time
import traceback
from pathlib import Path

LOG_NAME = "chat-errors.log"


class ChatError(Exception):
    """A problem with the chat's options or files, said in one line; `exit_code` is what
    the command line returns (2 for a user error)."""

    def __init__(self, message: str, exit_code: int = 2) -> None:
        super().__init__(message)
        self.exit_code = exit_code


def error_log_path() -> Path:
    """`$DIALOG_AGENT_LOG_DIR/chat-errors.log`, else under `$XDG_STATE_HOME/dialog-agent/`
    (default `~/.local/state/dialog-agent/`)."""
    folder = os.environ.get("DIALOG_AGENT_LOG_DIR")
    if not folder:
        state = os.environ.get("XDG_STATE_HOME") or os.path.join(
            os.path.expanduser("~"), ".local", "state")
        folder = os.path.join(state, "dialog-agent")
    return Path(folder) / LOG_NAME


def log_internal_error(error: BaseException, context: str = "") -> Path | None:
    """Append the traceback of `error` (with what the user typed, `context`) to the log;
    the log's path, or None when no log could be written (then nothing else is tried)."""
    stamp = time.strftime("%Y-%m-%d %H:%M:%S")
    entry = (f"--- {stamp} pid {os.getpid()}  input: {context!r}\n"
             + "".join(traceback.format_exception(error)))
    for path in (error_log_path(), Path(tempfile.gettempdir()) / f"dialog-agent-{LOG_NAME}"):
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with path.open("a", encoding="utf-8", errors="backslashreplace") as log:
                log.write(entry)
            return path
        except OSError:
            continue
    return None
