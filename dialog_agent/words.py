"""The words of a text, read one way everywhere: the tokenizer and the determiners.

`words` is what the NLU's fit checks compare: lower-case words, an apostrophe ending kept
("don't", "it's"), hyphens and other marks splitting ("oven-mitt" is "oven", "mitt", as the
dataset generator writes it). `breaks=True` keeps the marks that end a phrase (, . ! ? ; :)
as tokens of their own. `compounds=True` is the clarifier's reading: a typographic
apostrophe is an apostrophe and hyphenated words stay one ("left-hand", "t-shirt").
"""
from __future__ import annotations

import re

_WORD = r"[a-z0-9]+(?:'[a-z]+)?"
_COMPOUND = r"[a-z0-9]+(?:['-][a-z0-9]+)*"
_BREAK = r"[,.!?;:]"
_PATTERNS = {
    (compounds, breaks): re.compile((_COMPOUND if compounds else _WORD) + (f"|{_BREAK}" if breaks else ""))
    for compounds in (False, True) for breaks in (False, True)
}

# Words that open a noun phrase and say which one is meant, not what it is.
DEICTIC_DETERMINERS = frozenset({"this", "that", "these", "those"})
DETERMINERS = frozenset({"the", "a", "an", "my", "your", "our", "his", "her", "their", "some"}) \
    | DEICTIC_DETERMINERS
# Determiners that only ever open a noun phrase: "that" also opens a clause ("... the book that
# would be great"), "her" is also an object ("give her the cup").
ARTICLES = DETERMINERS - DEICTIC_DETERMINERS - {"her"}


def words(text: str, *, breaks: bool = False, compounds: bool = False) -> list[str]:
    """The lower-case words of `text` (see the module docstring for what a word is)."""
    lower = text.lower()
    if compounds:
        lower = lower.replace("’", "'")
    return _PATTERNS[compounds, breaks].findall(lower)
