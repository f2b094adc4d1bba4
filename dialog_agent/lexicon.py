"""Which COCO class does a noun the user said name? ("mug" -> "cup", "prong" -> "fork").

The decision of DESIGN §3 needs it to tell whether a hint names a candidate. The table holds
the COCO labels, their plurals and the synonyms of `data/coco_synonyms.yaml` (EPIC nouns and
everyday words). A longer phrase falls back on its head noun ("red mug" -> "cup",
"bottle of water" -> "bottle"), because people qualify objects ("the big cup") but the
detector only knows the class.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import yaml

from dialog_agent.labels import COCO_LABELS, pluralize
from dialog_agent.words import DETERMINERS

SYNONYMS_FILE = Path(__file__).resolve().parent / "data" / "coco_synonyms.yaml"
GENERIC_FILE = Path(__file__).resolve().parent / "data" / "generic_references.yaml"
ROOMS_FILE = Path(__file__).resolve().parent / "data" / "rooms.yaml"
CATEGORIES_FILE = Path(__file__).resolve().parent / "data" / "category_words.yaml"


@lru_cache(maxsize=1)
def synonyms() -> dict[str, tuple[str, ...]]:
    """COCO label -> the other nouns that name it (from `data/coco_synonyms.yaml`)."""
    data = yaml.safe_load(SYNONYMS_FILE.read_text(encoding="utf-8")) or {}
    table = data.get("synonyms", {})
    return {label: tuple(str(word) for word in words) for label, words in table.items()}


@lru_cache(maxsize=1)
def _table() -> dict[str, str]:
    table: dict[str, str] = {}
    for label, words in synonyms().items():
        for word in words:
            word = " ".join(word.lower().replace(":", " ").split()) if ":" in word else word
            table[word] = label
            table[pluralize(word)] = label
    for label in COCO_LABELS:  # a COCO label always names itself
        table[label] = label
        table[pluralize(label)] = label
    return table


def _normalise(noun: str) -> str:
    return " ".join(noun.lower().replace("-", " ").split())


def resolve_hint(noun: str) -> str | None:
    """The COCO label a noun names, or None when it names none."""
    phrase = _normalise(noun)
    table = _table()
    if phrase in table:
        return table[phrase]
    words = phrase.split(" ")
    if "of" in words[1:]:  # "bottle of water": the head comes before "of"
        head = " ".join(words[: words.index("of", 1)])
        return resolve_hint(head) if head != phrase else None
    for start in range(1, len(words)):  # "big red mug" -> "red mug" -> "mug"
        tail = " ".join(words[start:])
        if tail in table:
            return table[tail]
    return None


@lru_cache(maxsize=1)
def category_words() -> dict[str, frozenset[str]]:
    """Clarification noun -> the COCO labels it covers ("fruit" -> apple, banana, orange), from
    `data/category_words.yaml`."""
    data = yaml.safe_load(CATEGORIES_FILE.read_text(encoding="utf-8")) or {}
    return {str(word): frozenset(str(label) for label in labels)
            for word, labels in data.get("categories", {}).items()}


@lru_cache(maxsize=1)
def rooms() -> tuple[str, ...]:
    """The rooms of a home a robot can be sent to (`data/rooms.yaml`), in file order."""
    data = yaml.safe_load(ROOMS_FILE.read_text(encoding="utf-8")) or {}
    return tuple(_normalise(str(room)) for room in data.get("rooms", []))


def is_room(noun: str) -> bool:
    """"the kitchen", "kids room": a place to send things to, not a container."""
    return _without_determiners(noun) in rooms()


@lru_cache(maxsize=1)
def _generic_words() -> frozenset[str]:
    data = yaml.safe_load(GENERIC_FILE.read_text(encoding="utf-8")) or {}
    return frozenset(_normalise(str(word)) for word in data.get("generic", []))


def is_generic_reference(noun: str) -> bool:
    """True for words that point without naming a kind ("thing", "that fruit", "this drink").
    A phrase that names a COCO class ("soft toy" -> teddy bear) is never generic."""
    phrase = _without_determiners(noun)
    return phrase in _generic_words() and resolve_hint(phrase) is None


def _without_determiners(noun: str) -> str:
    """"that fruit" -> "fruit", "the kids room" -> "kids room" (normalised; a lone "that" stays)."""
    words = _normalise(noun).split(" ")
    while len(words) > 1 and words[0] in DETERMINERS:
        words = words[1:]
    return " ".join(words)

