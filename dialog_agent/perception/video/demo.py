"""A demo video for `dialog-agent chat --video`, made on the spot (`dialog-agent demo-video`):
a drawn hand points at a cup, goes down, then points at a bottle, over a table with a book
nobody points at; with its per-frame detections file (what a detector would report), so the
chat needs no detector weights.

Why drawn, not filmed: a video of a person cannot ship with the repository (size, consent),
and mediapipe recognises this drawn hand (tests/test_pointing_mediapipe.py), so the whole
video path (keypoints, pointing line, voting, the dialog) runs on it.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dialog_agent.perception.video.geometry import Box
from dialog_agent.perception.video.render import draw_boxes, index_axis, pointing_frame

WIDTH, HEIGHT, FPS = 640, 480, 30.0
VIDEO_FILE, DETECTIONS_FILE = "demo_pointing.mp4", "demo_detections.json"


@dataclass(frozen=True)
class Gesture:
    """The hand at `wrist`, its index turned `angle_deg` (0 = up, + = clockwise), aiming at
    the object `label` (drawn `reach` pixels beyond the fingertip)."""

    label: str
    object_id: int
    wrist: tuple[float, float]
    angle_deg: float
    reach: float = 110.0

    def target_box(self, half: float = 25.0) -> Box:
        tip, direction = index_axis(self.wrist, 35.0, self.angle_deg)
        x, y = tip[0] + self.reach * direction[0], tip[1] + self.reach * direction[1]
        return (x - half, y - half, x + half, y + half)


GESTURES = (Gesture("cup", 1, (260.0, 320.0), -30.0), Gesture("bottle", 2, (380.0, 320.0), 30.0))
BOOK = ("book", 3, (300.0, 40.0, 360.0, 100.0))


def _objects() -> list[tuple[str, int, Box]]:
    return [(g.label, g.object_id, g.target_box()) for g in GESTURES] + [BOOK]


def demo_frames(rise: int = 10, hold: int = 40, rest: int = 45) -> list[Any]:
    """The BGR frames: for each gesture the hand rises, holds, and leaves for `rest` frames."""
    import numpy as np

    boxes = [box for _, _, box in _objects()]
    empty = draw_boxes(np.full((HEIGHT, WIDTH, 3), 60, np.uint8), boxes)
    frames = [empty] * rest
    for gesture in GESTURES:
        x, y = gesture.wrist
        frames += [pointing_frame(WIDTH, HEIGHT, boxes, center=(x, y + 8 * (rise - i)),
                                  angle_deg=gesture.angle_deg) for i in range(rise)]
        frames += [pointing_frame(WIDTH, HEIGHT, boxes, center=gesture.wrist,
                                  angle_deg=gesture.angle_deg)] * hold
        frames += [empty] * rest
    return frames


def write_demo_video(folder: str | Path) -> tuple[Path, Path]:
    """Write (video, detections JSON) into `folder`; OSError when it cannot be written,
    RuntimeError when OpenCV cannot encode the video."""
    import cv2

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    frames = demo_frames()
    video = folder / VIDEO_FILE
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), FPS, (WIDTH, HEIGHT))
    if not writer.isOpened():
        raise RuntimeError(f"{video}: OpenCV cannot write an mp4v video here")
    for frame in frames:
        writer.write(frame)
    writer.release()
    per_frame = [{"label": label, "bbox": [round(v, 1) for v in box], "id": object_id}
                 for label, object_id, box in _objects()]
    detections = folder / DETECTIONS_FILE
    detections.write_text(json.dumps({"width": WIDTH, "height": HEIGHT,
                                      "frames": [per_frame] * len(frames)}), encoding="utf-8")
    return video, detections
