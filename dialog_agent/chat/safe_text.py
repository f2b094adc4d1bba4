"""User, scene and file text printed as text: no rich markup, no terminal control codes.

Why: the chat prints what the user typed, what a scene file names and what an error quotes.
Rich would read `[/]` as markup (and crash), and an ANSI escape in a label would be written
raw to the terminal. `clean` makes any string printable as itself; `ChatConsole` is a
Console that never interprets markup or emoji codes and cleans every string it renders, so
a forgotten call site is still safe.
"""
from __future__ import annotations

import unicodedata
from typing import Any

from rich.console import Console
from rich.text import Text

QUOTE_LIMIT = 80  # at most this many characters of bad input in a message
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}
_UNSAFE_CATEGORIES = {"Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"}


def _escape(char: str) -> str:
    if char in _NAMED:
        return _NAMED[char]
    code = ord(char)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000 \
        else f"\\U{code:08x}"


def clean(text: Any, *, keep_newlines: bool = False, limit: int | None = None) -> str:
    """`text` with every control, format, surrogate, private-use and unassigned character
    written as an escape (`\\x1b`, `\\u202e`), cut to `limit` characters (with "...")."""
    text = str(text)
    if limit is not None and len(text) > limit:
        text = text[:limit] + "..."
    out = []
    for char in text:
        if char.isascii() and char.isprintable() or char == "\n" and keep_newlines:
            out.append(char)
        elif char == " " or unicodedata.category(char) not in _UNSAFE_CATEGORIES:
            out.append(char)
        else:
            out.append(_escape(char))
    return "".join(out)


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
