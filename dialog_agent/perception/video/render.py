"""Frames drawn by code that mediapipe recognises: a flat skin-coloured pointing hand.

There is no photo of a hand to ship (and nothing may be downloaded), so tests and the
benchmark draw one: palm, forearm, three short curled fingers, a long index and a thumb,
softened by a blur. mediapipe 0.10.14's palm detector and hand landmarker find it and put
the index landmarks along the drawn finger (within a few degrees), which lets the whole
mediapipe path run on known geometry. Needs OpenCV and numpy (the vision extra).
"""
from __future__ import annotations

import math
from typing import Any, Sequence

from dialog_agent.perception.video.geometry import Box, Point

SKIN = (120, 160, 220)  # BGR
CREASE = (90, 120, 180)


def pointing_direction(angle_deg: float) -> Point:
    """Image direction of the index finger of a hand drawn with `angle_deg` (0 = up,
    positive = turned clockwise on screen)."""
    a = math.radians(angle_deg)
    return math.sin(a), -math.cos(a)


def index_axis(center: Point = (320.0, 300.0), scale: float = 35.0, angle_deg: float = -30.0) -> tuple[Point, Point]:
    """(fingertip, direction) of the drawn index finger: where its axis leaves the hand."""
    a = math.radians(angle_deg)
    x, y = 0.85, -1.9 - 2.6
    tip = (center[0] + scale * (x * math.cos(a) - y * math.sin(a)),
           center[1] + scale * (x * math.sin(a) + y * math.cos(a)))
    return tip, pointing_direction(angle_deg)


def draw_pointing_hand(
    frame: Any, center: Point = (320.0, 300.0), scale: float = 35.0, angle_deg: float = -30.0,
    blur: int = 7,
) -> Any:
    """Draw a hand pointing with the index into `frame` (BGR uint8, changed in place;
    returned for chaining). `center` is the wrist, `scale` about a finger's width."""
    import cv2

    cx, cy = center
    a = math.radians(angle_deg)

    def at(x: float, y: float) -> tuple[int, int]:
        return (int(cx + scale * (x * math.cos(a) - y * math.sin(a))),
                int(cy + scale * (x * math.sin(a) + y * math.cos(a))))

    import numpy as np

    palm = np.array([at(-1.0, 0), at(1.0, 0), at(1.1, -1.8), at(-1.1, -1.9)], np.int32)
    cv2.fillPoly(frame, [palm], SKIN)
    cv2.ellipse(frame, at(0, -0.9), (int(scale * 1.1), int(scale * 1.1)), angle_deg, 0, 360, SKIN, -1)
    cv2.line(frame, at(0, 0), at(0, 2.5), SKIN, int(scale * 1.6))  # forearm
    for i, (x, length) in enumerate(((-0.8, 0.6), (-0.25, 0.6), (0.3, 0.6), (0.85, 2.6))):
        width = int(scale * (0.42 if i < 3 else 0.46))
        cv2.line(frame, at(x, -1.7), at(x, -1.9 - length), SKIN, width)
        cv2.circle(frame, at(x, -1.9 - length), width // 2, SKIN, -1)
        if length > 1:
            for k in (0.35, 0.65):
                y = -1.9 - length * k
                cv2.line(frame, at(x - 0.18, y), at(x + 0.18, y), CREASE, 1)
    cv2.line(frame, at(1.0, -0.6), at(2.0, -1.6), SKIN, int(scale * 0.5))  # thumb
    cv2.circle(frame, at(2.0, -1.6), int(scale * 0.25), SKIN, -1)
    if blur > 1:
        frame[:] = cv2.GaussianBlur(frame, (blur | 1, blur | 1), 0)
    return frame


def draw_boxes(frame: Any, boxes: Sequence[Box], colour: tuple[int, int, int] = (40, 40, 170)) -> Any:
    """Filled object boxes (before the hand, so the blur softens them alike)."""
    import cv2

    for x1, y1, x2, y2 in boxes:
        cv2.rectangle(frame, (int(x1), int(y1)), (int(x2), int(y2)), colour, -1)
    return frame


def pointing_frame(width: int = 640, height: int = 480, boxes: Sequence[Box] = (),
                   background: int = 60, **hand: Any) -> Any:
    """A whole BGR frame: background, boxes, the pointing hand."""
    import numpy as np

    frame = np.full((height, width, 3), background, np.uint8)
    draw_boxes(frame, boxes)
    return draw_pointing_hand(frame, **hand)
