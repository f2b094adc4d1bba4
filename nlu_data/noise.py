"""Typing noise: the slips of people who type fast ("opne", "plese", "coudl") and random
capitals. Arguments of the call are never touched: the meaning copies them from the
utterance, and a misspelt object would change what the target names."""
from __future__ import annotations

import random
import re

from nlu_data.language import knobs

_WORD = re.compile(r"[A-Za-z]+")
_SPOKEN_WORD = re.compile(r"[A-Za-z][A-Za-z']*")  # "let's" is one word for capitals
TYPO_KINDS = ("swap", "drop", "double")


def typo(text: str, protected: set[str], rng: random.Random) -> str | None:
    """One slip in one word of four letters or more that is not in `protected` (lower case):
    two neighbouring letters swapped, a letter dropped or doubled; the first letter stays
    (people rarely miss it). None when no word qualifies."""
    words = [m for m in _WORD.finditer(text) if len(m.group()) >= 4 and m.group().lower() not in protected]
    if not words:
        return None
    match = rng.choice(words)
    word = match.group()
    kind = rng.choice(TYPO_KINDS)
    i = rng.randrange(1, len(word) - 1)
    if kind == "swap":
        if word[i] == word[i + 1]:
            return None
        changed = word[:i] + word[i + 1] + word[i] + word[i + 2:]
    elif kind == "drop":
        changed = word[:i] + word[i + 1:]
    else:
        changed = word[:i] + word[i] + word[i:]
    return text[:match.start()] + changed + text[match.end():]


def random_capitals(text: str, rng: random.Random) -> str:
    """Capitals where people (or their phones) put them: a shouted word, Title Case, all caps."""
    k = knobs("noise")
    r = rng.random()
    if r < k["all_caps_below"]:
        return text.upper()
    if r < k["title_case_below"]:
        return _SPOKEN_WORD.sub(lambda m: m.group()[0].upper() + m.group()[1:], text)
    words = list(_WORD.finditer(text))
    if not words:
        return text
    match = rng.choice(words)
    return text[:match.start()] + match.group().upper() + text[match.end():]
