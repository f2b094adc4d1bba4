"""Text from files, users and models made safe to print: every control character escaped.

Why: a story name, an utterance or a scene label may hold a clear-screen sequence, an OSC-8
link or a right-to-left override; printed raw, it rewrites the user's terminal or breaks an
XML report. `clean` writes each such character as an escape (`\\x1b`, `\\u202e`). The chat
(dialog_agent/chat/safe_text.py) and the story reports use this one definition.
"""
from __future__ import annotations

import unicodedata
from typing import Any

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
