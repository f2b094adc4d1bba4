"""The generator's language data (`language.yaml`) and the EPIC class tables, loaded once.

Keeping the words in YAML lets a reviewer read and extend the frames, references and surface
verbs without touching the sampling logic.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

LANGUAGE_FILE = Path(__file__).resolve().parent / "language.yaml"


@dataclass(frozen=True)
class Frame:
    """A request frame: `template` holds `{c}` (a clause) or `{np}` (a noun phrase)."""

    id: str
    template: str
    question: bool


@lru_cache(maxsize=1)
def language() -> dict[str, Any]:
    from dialog_agent.lexicon import rooms

    data = yaml.safe_load(LANGUAGE_FILE.read_text(encoding="utf-8"))
    data["destination_rooms"] = list(rooms())
    return data


def _frames(section: str, prefix: str = "") -> tuple[Frame, ...]:
    return tuple(
        Frame(prefix + key, value["t"], bool(value.get("q", False)))
        for key, value in language()[section].items()
    )


@lru_cache(maxsize=1)
def clause_frames() -> tuple[Frame, ...]:
    return _frames("frames")


@lru_cache(maxsize=1)
def carry_np_frames() -> tuple[Frame, ...]:
    return _frames("carry_np_frames", "np:")


@lru_cache(maxsize=1)
def category_words_for() -> dict[str, tuple[str, ...]]:
    """COCO label -> the category words that cover it ("apple" -> fruit, food, snack)."""
    table: dict[str, list[str]] = {}
    for word, labels in language()["categories"].items():
        for label in labels:
            table.setdefault(label, []).append(word)
    return {label: tuple(words) for label, words in table.items()}


def knobs(section: str) -> dict[str, Any]:
    """One group of the generator's probabilities and counts (`knobs:` in language.yaml)."""
    return language()["knobs"][section]
