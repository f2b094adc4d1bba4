"""The nouns of one domain: which object label a noun the user said names ("mug" -> "cup",
"prong" -> "fork"), the places things are sent to and the words that point without naming
a kind. `Domain.lexicon` builds one from a domain file (the decision of DESIGN §3 needs it to
tell whether a hint names a candidate). A longer phrase falls back on its head noun ("red
mug" -> "cup", "bottle of water" -> "bottle"), because people qualify objects ("the big
cup") but the detector only knows the class. The generic words ("thing", "this") are general
English (`data/generic_references.yaml`); a domain may add its own.
"""
from __future__ import annotations

from functools import cached_property, lru_cache
from pathlib import Path
from typing import Iterable, Mapping

import yaml

from dialog_agent.labels import pluralize
from dialog_agent.words import DETERMINERS

GENERIC_FILE = Path(__file__).resolve().parents[1] / "data" / "generic_references.yaml"


def _normalise(noun: str) -> str:
    return " ".join(noun.lower().replace("-", " ").split())


@lru_cache(maxsize=1)
def general_generic_words() -> frozenset[str]:
    """The words of any domain that refer without naming a kind (`data/generic_references.yaml`)."""
    data = yaml.safe_load(GENERIC_FILE.read_text(encoding="utf-8")) or {}
    return frozenset(_normalise(str(word)) for word in data.get("generic", []))


class Lexicon:
    """The nouns of one domain: labels, synonyms, places, generic and group words."""

    def __init__(self, labels: Iterable[str], synonyms: Mapping[str, tuple[str, ...]],
                 rooms: Iterable[str] = (), generic: Iterable[str] = (),
                 group_words: Mapping[str, Iterable[str]] | None = None) -> None:
        self.labels = tuple(labels)
        self.synonyms: dict[str, tuple[str, ...]] = {label: tuple(words) for label, words in synonyms.items()}
        self.rooms: tuple[str, ...] = tuple(_normalise(str(room)) for room in rooms)
        self._generic = general_generic_words() | {_normalise(w) for w in generic}
        if group_words is None:  # each category word (and its plural) covers its labels
            group_words = {}
        self.group_words: dict[str, frozenset[str]] = {
            str(word): frozenset(str(label) for label in covered) for word, covered in group_words.items()}

    @cached_property
    def _table(self) -> dict[str, str]:
        table: dict[str, str] = {}
        for label, words in self.synonyms.items():
            for word in words:
                word = " ".join(word.lower().replace(":", " ").split()) if ":" in word else word
                table[word] = label
                table[pluralize(word)] = label
        for label in self.labels:  # a label always names itself
            table[label] = label
            table[pluralize(label)] = label
        return table

    def resolve_hint(self, noun: str) -> str | None:
        """The label a noun names, or None when it names none."""
        phrase = _normalise(noun)
        table = self._table
        if phrase in table:
            return table[phrase]
        words = phrase.split(" ")
        if "of" in words[1:]:  # "bottle of water": the head comes before "of"
            head = " ".join(words[: words.index("of", 1)])
            return self.resolve_hint(head) if head != phrase else None
        for start in range(1, len(words)):  # "big red mug" -> "red mug" -> "mug"
            tail = " ".join(words[start:])
            if tail in table:
                return table[tail]
        return None

    def is_room(self, noun: str) -> bool:
        """"the kitchen", "kids room": a place to send things to, not a container."""
        return _without_determiners(noun) in self.rooms

    def is_generic_reference(self, noun: str) -> bool:
        """True for words that point without naming a kind ("thing", "that fruit", "this drink").
        A phrase that names a label ("soft toy" -> teddy bear) is never generic."""
        phrase = _without_determiners(noun)
        return phrase in self._generic and self.resolve_hint(phrase) is None


def _without_determiners(noun: str) -> str:
    """"that fruit" -> "fruit", "the kids room" -> "kids room" (normalised; a lone "that" stays)."""
    words = _normalise(noun).split(" ")
    while len(words) > 1 and words[0] in DETERMINERS:
        words = words[1:]
    return " ".join(words)
