"""How an object label is written where it can become an API call argument (`carry #cup`),
and how an error quotes bad input. Below both the source format (`nlu_io`) and the domain
files (`domains`), which check their labels with the same rule (nlu_io's docstring states it).
"""
from __future__ import annotations

import re
import unicodedata

MAX_LABEL_CHARS = 60
QUOTE_CHARS = 80  # the most of a bad input an error message repeats
_LABEL_RE = re.compile(r"[a-z0-9][a-z0-9 '\-./&:]*")
_LABEL_CHAR_RE = re.compile(r"[a-z0-9 '\-./&:]")
_LABEL_CHARS = "a-z, 0-9, space and ' - . / & :"


class SourceFormatError(ValueError):
    """A source string that is not `p | objects | utterance` (or a label that cannot be one)."""


def excerpt(text: str, limit: int = QUOTE_CHARS) -> str:
    """`repr` of at most `limit` characters of `text`, so an error never echoes a huge line."""
    if len(text) <= limit:
        return repr(text)
    return f"{text[:limit]!r}... ({len(text)} characters)"


def check_label(raw: str) -> str:
    """The label as an API call argument can carry it (lower case, single spaces), or a
    SourceFormatError naming what is wrong (see the module docstring for the rule)."""
    label = " ".join(raw.split()).lower()
    if len(label) > MAX_LABEL_CHARS:
        raise SourceFormatError(
            f"label {excerpt(label)} is longer than {MAX_LABEL_CHARS} characters"
        )
    if not _LABEL_RE.fullmatch(label):
        bad = next((c for c in label if not _LABEL_CHAR_RE.fullmatch(c)), None)
        if bad is None:
            what = f"it starts with {label[:1]!r}"
        elif unicodedata.category(bad)[0] == "C":
            what = f"it holds the control or format character U+{ord(bad):04X}"
        else:
            what = f"it holds {bad!r}"
        raise SourceFormatError(
            f"label {excerpt(label)} cannot be part of an API call: {what} (a label is "
            f"{_LABEL_CHARS}, starting with a letter or digit)"
        )
    return label
