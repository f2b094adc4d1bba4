"""Candidate probabilities: how likely each box is the target, given the pointing ray.

"Find it like a dog" weighs targets by the normalised inverse Euclidean distance between
the pointing ray and each target. Here the distance is from the box centre to the ray (a
box the ray crosses near its middle beats one it clips at a corner), plus a softening
term `eps` so that a ray through a centre gives a large but finite weight:

    w_i = 1 / (d_i + eps),    score_i = w_i / sum_j w_j   (over every box in the frame)

Normalising over all visible boxes, not only the candidates, keeps the scores of the
candidates honest: when the ray also passes close to boxes it does not cross, the
candidates' scores add up to less than 1.
"""
from __future__ import annotations

from typing import Sequence

from dialog_agent.perception.video.geometry import Box, Ray, box_center, point_ray_distance


def inverse_distance_scores(ray: Ray, boxes: Sequence[Box], eps: float) -> list[float]:
    """One score per box, summing to 1 (an empty list for no boxes)."""
    if not boxes:
        return []
    eps = max(eps, 1e-6)
    weights = [1.0 / (point_ray_distance(box_center(box), ray) + eps) for box in boxes]
    total = sum(weights)
    return [w / total for w in weights]


def default_eps(width: float, height: float) -> float:
    """1% of the image diagonal: distances below it hardly change the weight."""
    return 0.01 * (width * width + height * height) ** 0.5
