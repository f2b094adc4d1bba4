"""User, scene and file text printed as text: no rich markup, no terminal control codes.

Why: the chat prints what the user typed, what a scene file names and what an error quotes.
Rich would read `[/]` as markup (and crash), and an ANSI escape in a label would be written
raw to the terminal. `clean` (dialog_agent/escaped_text.py, shared with the story reports)
makes any string printable as itself; `ChatConsole` is a
Console that never interprets markup or emoji codes and cleans every string it renders, so
a forgotten call site is still safe.
"""
from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.text import Text

from dialog_agent.escaped_text import clean  # noqa: F401 (the chat's callers import it here)

QUOTE_LIMIT = 80  # at most this many characters of bad input in a message


def quote(text: Any, limit: int = QUOTE_LIMIT) -> str:
    """A piece of bad input for an error message: cleaned and at most `limit` characters."""
    return clean(text, limit=limit)


def plain(text: Any, style: str | None = None, *, keep_newlines: bool = False) -> Text:
    """A rich Text that shows `text` literally (escapes as in `clean`)."""
    return Text(clean(text, keep_newlines=keep_newlines), style=style or "")


def has_undecodable(text: str) -> bool:
    """True when a line read with errors='surrogateescape' held bytes that are not UTF-8."""
    return any("\udc80" <= char <= "\udcff" for char in text)


class ChatConsole(Console):
    """A Console for the chat: markup and emoji codes off, and every string it renders
    cleaned (newlines kept, for multi-line help)."""

    def __init__(self, **options: Any) -> None:
        options.setdefault("markup", False)
        options.setdefault("emoji", False)
        options.setdefault("highlight", False)
        super().__init__(**options)

    def render_str(self, text: str, *args: Any, **options: Any) -> Text:  # noqa: D102
        options["markup"] = False
        options["emoji"] = False
        return super().render_str(clean(text, keep_newlines=True), *args, **options)
