"""Which COCO class does a noun the user said name? ("mug" -> "cup", "prong" -> "fork").

The decision of DESIGN §3 needs it to tell whether a hint names a candidate. This first
version knows the COCO labels and their plurals; the dataset generator's EPIC-noun mapping
extends it.
"""
from __future__ import annotations

from functools import lru_cache

from dialog_agent.labels import COCO_LABELS, pluralize


@lru_cache(maxsize=1)
def _table() -> dict[str, str]:
    table: dict[str, str] = {}
    for label in COCO_LABELS:
        table[label] = label
        table[pluralize(label)] = label
    return table


def resolve_hint(noun: str) -> str | None:
    """The COCO label a noun names, or None when it names none."""
    return _table().get(" ".join(noun.lower().split()))
