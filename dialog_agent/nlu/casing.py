"""An argument as the user wrote it: the model reads the utterance lower-cased, but a name
keeps the user's capitals ("give this to Maria" is `carry #, Maria`, not `maria`).

The span the model copied is looked up in the original text and its capitals are kept,
except where they say nothing about the word: at the start of a sentence ("Milk, please"),
or when the whole utterance is shouted or in Title Case ("BRING ME THE MILK")."""
from __future__ import annotations

import re

_WORD = re.compile(r"[A-Za-z][A-Za-z']*")
_SENTENCE_START = re.compile(r"(?:^|[.!?]\s+)[\W_]*$")


def _styled_throughout(original: str) -> bool:
    """Capitals that mark no word: every word upper case, or every word capitalised."""
    words = _WORD.findall(original)
    if len(words) < 2:
        return False
    return all(w.isupper() for w in words) or all(w[0].isupper() for w in words)


def as_written(span: str, original: str, start: int | None = None) -> str:
    """`span` (a lower-cased piece of `original`, at char `start` of it when given, else its
    first whole-word occurrence) with the capitals the user wrote in it; `span` itself when
    they carry no meaning or the span cannot be found as is."""
    if not span or span != span.lower() or len(original) != len(original.lower()):
        return span
    lowered = original.lower()
    if start is None:
        start = _find_word_span(lowered, span)
        if start is None:
            return span
    written = original[start:start + len(span)]
    if written.lower() != span or written == span:
        return span
    if _SENTENCE_START.search(original[:start]) or _styled_throughout(original):
        return span
    return written


def _find_word_span(lowered: str, span: str) -> int | None:
    """The first place `span` stands in `lowered` as whole words."""
    for match in re.finditer(re.escape(span), lowered):
        before = lowered[match.start() - 1] if match.start() else " "
        after = lowered[match.end()] if match.end() < len(lowered) else " "
        if not before.isalnum() and not after.isalnum():
            return match.start()
    return None
