"""The interface of clarifiers (CLIP and attributes): which candidates does the text fit?"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, Sequence

from dialog_agent.cache import SeenObject


@dataclass(frozen=True)
class ClarifierResult:
    """Scores per candidate id (higher is better) and the ids kept above the threshold."""

    scores: dict[int, float]
    kept: tuple[int, ...]


class Clarifier(Protocol):
    name: str

    def clarify(
        self, text: str, candidates: Sequence[SeenObject], image_path: str | None
    ) -> ClarifierResult:
        """Score each candidate against `text`; keep those above the clarifier's threshold."""
        ...
