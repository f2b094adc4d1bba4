"""Word error rate: edits (substitutions, insertions, deletions) over reference words."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class WordErrors:
    """Edits and reference words summed over many utterances; `rate` is their ratio."""

    edits: int = 0
    words: int = 0

    def add(self, reference: list[str], hypothesis: list[str]) -> None:
        self.edits += edit_distance(reference, hypothesis)
        self.words += len(reference)

    @property
    def rate(self) -> float:
        return self.edits / self.words if self.words else 0.0


def edit_distance(reference: list[str], hypothesis: list[str]) -> int:
    """Levenshtein distance over words."""
    previous = list(range(len(hypothesis) + 1))
    for i, word in enumerate(reference, start=1):
        current = [i]
        for j, other in enumerate(hypothesis, start=1):
            current.append(min(previous[j] + 1, current[j - 1] + 1,
                               previous[j - 1] + (word != other)))
        previous = current
    return previous[-1]
