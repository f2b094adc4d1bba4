"""Which two keypoints define the pointing line: each method is selectable by name.

forefinger (Constantin et al., Sect. 3.1): two adjacent points on the index finger (knuckle -> middle
joint, the longest phalanx, so pixel noise tilts it least). forearm (Constantin et al.): elbow -> wrist.
eye / nose / shoulder -> wrist: the head-hand and arm vectors of "Find it like a dog" (the
eye and shoulder on the pointing arm's side). The ray starts at the second point (the hand)
and runs away from the first.
"""
from __future__ import annotations

from dataclasses import dataclass

from dialog_agent.perception.video.geometry import Point, Ray, ray_through
from dialog_agent.perception.video.keypoints import Keypoints

# method -> (base point, tip point candidates in order of preference); "{s}" is the side.
LINE_METHODS: dict[str, tuple[str, tuple[str, ...]]] = {
    "forefinger": ("{s}_hand_index_mcp", ("{s}_hand_index_pip",)),
    "forearm": ("{s}_elbow", ("{s}_wrist", "{s}_hand_wrist")),
    "eye": ("{s}_eye", ("{s}_wrist", "{s}_hand_wrist")),
    "nose": ("nose", ("{s}_wrist", "{s}_hand_wrist")),
    "shoulder": ("{s}_shoulder", ("{s}_wrist", "{s}_hand_wrist")),
}
METHODS = tuple(LINE_METHODS)


@dataclass(frozen=True)
class PointingLine:
    """The line of one frame: where it starts and points, and how sure the keypoints are."""

    ray: Ray
    base: Point
    tip: Point
    confidence: float  # the lower confidence of its two keypoints


def check_method(method: str) -> str:
    """The method name, or ValueError listing the valid ones."""
    if method not in LINE_METHODS:
        raise ValueError(f"unknown pointing method {method!r}; choose one of {', '.join(METHODS)}")
    return method


def pointing_line(keypoints: Keypoints, method: str, side: str) -> PointingLine | None:
    """The pointing line of `side`'s arm by `method`, or None when its points are missing."""
    base_name, tip_names = LINE_METHODS[check_method(method)]
    base_name = base_name.format(s=side)
    base = keypoints.get(base_name)
    if base is None:
        return None
    for tip_name in tip_names:
        tip_name = tip_name.format(s=side)
        tip = keypoints.get(tip_name)
        if tip is None:
            continue
        ray = ray_through(base, tip)
        if ray is None:
            return None
        confidence = min(keypoints.confidence(base_name), keypoints.confidence(tip_name))
        return PointingLine(ray=ray, base=base, tip=tip, confidence=confidence)
    return None
