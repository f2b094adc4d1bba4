"""Seeded draws shared by the generator's parts."""
from __future__ import annotations

import random
from typing import Sequence, TypeVar

T = TypeVar("T")


def weighted(rng: random.Random, pairs: Sequence[tuple[float, T]]) -> T:
    """One value of (weight, value) pairs, in proportion to the weights (one draw)."""
    total = sum(w for w, _ in pairs)
    r = rng.random() * total
    for weight, value in pairs:
        r -= weight
        if r <= 0:
            return value
    return pairs[-1][1]


def some_labels(rng: random.Random, pool: Sequence[str], none_share: float, counts: Sequence[int]) -> list[str]:
    """Candidates beside an unpointed request: none (with `none_share`), else a count drawn
    from `counts` of labels from `pool`."""
    if rng.random() < none_share:
        return []
    return [rng.choice(pool) for _ in range(rng.choice(counts))]
