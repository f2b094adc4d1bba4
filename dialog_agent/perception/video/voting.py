"""Turning per-frame candidate sets into one answer per gesture.

Two votes, from two papers:
- majority (Constantin et al. Sect. 3.1): over the frames of the hold phase, an object is a
  final candidate when the line met it in more than half of the frames that voted.
- temporal consensus (the drone-guidance paper): a per-frame answer is accepted only when
  k of the last n frames agree on it, and a frame whose confidence is below a threshold
  does not vote (it still takes its place in the window). The pipeline votes with each
  frame's best box (the one the line passes nearest its centre) and uses the consensus as
  the gate "has the hold produced a stable answer at all" -- a hold without it is not
  reported -- and to report candidates early, while the person is still pointing.
"""
from __future__ import annotations

from collections import Counter, deque
from dataclasses import dataclass
from typing import Hashable, Iterable, Sequence


def majority(frames: Sequence[Iterable[Hashable]]) -> list[Hashable]:
    """Objects present in more than half of `frames` (each frame: the objects its line met),
    ordered by how often they were met, then by first appearance."""
    counts: Counter[Hashable] = Counter()
    first_seen: dict[Hashable, int] = {}
    for index, frame in enumerate(frames):
        for key in dict.fromkeys(frame):  # once per frame, in the frame's order
            counts[key] += 1
            first_seen.setdefault(key, index)
    need = len(frames) / 2.0
    winners = [key for key, count in counts.items() if count > need]
    return sorted(winners, key=lambda key: (-counts[key], first_seen[key]))


@dataclass(frozen=True)
class ConsensusConfig:
    k: int = 4  # votes that must agree ...
    n: int = 5  # ... among the last n frames
    min_confidence: float = 0.5  # frames below this do not vote


class TemporalConsensus:
    """k-of-n agreement with a confidence gate; `push` returns the agreed answer or None."""

    def __init__(self, config: ConsensusConfig | None = None) -> None:
        self.config = config or ConsensusConfig()
        if not 1 <= self.config.k <= self.config.n:
            raise ValueError(f"consensus needs 1 <= k <= n, got k={self.config.k}, n={self.config.n}")
        self._window: deque[Hashable | None] = deque(maxlen=self.config.n)

    def reset(self) -> None:
        self._window.clear()

    def push(self, answer: Hashable, confidence: float) -> Hashable | None:
        """Add one frame's answer; a frame below the confidence threshold adds an abstention."""
        self._window.append(answer if confidence >= self.config.min_confidence else None)
        counts = Counter(vote for vote in self._window if vote is not None)
        if not counts:
            return None
        answer, votes = counts.most_common(1)[0]
        return answer if votes >= self.config.k else None
