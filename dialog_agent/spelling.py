"""Typing slips in the nouns of a request ("opne the frigde", "that cpu"): an argument word
that is no known noun, but is one slip away from exactly one known noun, is read as it.

The model copies the words of the request, slips included; the decision reads a slipped
noun as the noun meant, so "bring me the frigde" is `carry fridge` and "that mguu" still
names the mug pointed at. Known nouns are the domain's labels and their synonyms, its places
and the nouns of its activities (for the kitchen: the EPIC-KITCHENS noun classes). A slip is two neighbouring letters
swapped, a letter dropped, doubled, added or replaced. Left as they are: words under four
letters, words with capitals (a name), plurals of known nouns, English words (pyspellchecker's
dictionary: "friend" is no slip of "fried"), and words with two or more near nouns. The
dictionary (a few seconds to load) is read only when a word is near a known noun."""
from __future__ import annotations

import ast
import csv
import re
from functools import lru_cache
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

MIN_LENGTH = 4
_LETTERS = "abcdefghijklmnopqrstuvwxyz"
_WORD = re.compile(r"[a-z]+")
_ANY_WORD = re.compile(r"[A-Za-z]+")


def known_nouns(domain: "Domain | None" = None) -> frozenset[str]:
    """Every single word of the nouns the domain (default: the kitchen) knows."""
    from dialog_agent.domains import load_domain

    return _known_nouns(load_domain(domain))


@lru_cache(maxsize=8)
def _known_nouns(domain: "Domain") -> frozenset[str]:
    lexicon = domain.lexicon
    phrases: list[str] = list(domain.labels) + list(lexicon.rooms)
    for label, words in lexicon.synonyms.items():
        phrases += [label, *words]
    if domain.activities.epic_dir is not None:
        with (domain.activities.epic_dir / "noun_classes.csv").open(encoding="utf-8", newline="") as handle:
            for row in csv.DictReader(handle):
                phrases.append(row["key"])
                phrases += ast.literal_eval(row["instances"])
    for split in domain.activities.phrases.values():
        phrases += split
    return frozenset(w for phrase in phrases for w in _WORD.findall(phrase.lower().replace(":", " ")))


def _is_known(word: str, nouns: frozenset[str]) -> bool:
    if word in nouns:
        return True
    stems = [word[:-1]] if word.endswith("s") else []
    if word.endswith("es"):
        stems.append(word[:-2])
    if word.endswith("ies"):
        stems.append(word[:-3] + "y")
    return any(stem in nouns for stem in stems)


def _one_slip_away(word: str) -> set[str]:
    splits = [(word[:i], word[i:]) for i in range(len(word) + 1)]
    swapped = {a + b[1] + b[0] + b[2:] for a, b in splits if len(b) > 1}
    dropped = {a + b[1:] for a, b in splits if b}
    replaced = {a + c + b[1:] for a, b in splits if b for c in _LETTERS}
    added = {a + c + b for a, b in splits for c in _LETTERS}
    return (swapped | dropped | replaced | added) - {word}


@lru_cache(maxsize=1)
def _english():
    from spellchecker import SpellChecker

    return SpellChecker(language="en", distance=1)


def corrected_word(word: str, domain: "Domain | None" = None) -> str:
    """The known noun of the domain (default: the kitchen) `word` is a slip of, or `word`."""
    from dialog_agent.domains import load_domain

    return _corrected_word(word, load_domain(domain))


@lru_cache(maxsize=4096)
def _corrected_word(word: str, domain: "Domain") -> str:
    if len(word) < MIN_LENGTH or not word.isalpha() or not word.islower():
        return word
    nouns = known_nouns(domain)
    if _is_known(word, nouns):
        return word
    near = [w for w in _one_slip_away(word) if len(w) >= MIN_LENGTH and w in nouns]
    if len(near) != 1 or word in _english():
        return word
    return near[0]


def corrected(phrase: str, domain: "Domain | None" = None) -> str:
    """`phrase` with each slipped word read as the noun meant ("the frigde" -> "the fridge")."""
    return _ANY_WORD.sub(lambda m: corrected_word(m.group(), domain), phrase)
