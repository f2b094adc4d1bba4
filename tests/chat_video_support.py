"""A short synthetic video of a drawn hand pointing at a cup, with its detections file, for
the chat's --video tests and the tmux demo. mediapipe recognises the drawn hand (see
test_pointing_mediapipe.py); the boxes come from the detections file."""
from __future__ import annotations

import json
from pathlib import Path

from dialog_agent.perception.video.render import draw_boxes, index_axis, pointing_frame

WRIST, ANGLE = (320.0, 300.0), -30.0
TIP, DIRECTION = index_axis(WRIST, 35.0, ANGLE)
CUP = (TIP[0] + 110 * DIRECTION[0] - 25, TIP[1] + 110 * DIRECTION[1] - 25,
       TIP[0] + 110 * DIRECTION[0] + 25, TIP[1] + 110 * DIRECTION[1] + 25)
BOOK = (480.0, 60.0, 540.0, 120.0)


def write_pointing_video(folder: Path, rest_after: int = 8) -> tuple[Path, Path]:
    """(video.mp4, detections.json): the hand comes up, holds on the cup, goes away."""
    import cv2
    import numpy as np

    path = folder / "pointing.mp4"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 30.0, (640, 480))
    boxes = [CUP, BOOK]
    frames = [pointing_frame(boxes=boxes, center=(WRIST[0], WRIST[1] + 8 * (10 - i)),
                             angle_deg=ANGLE) for i in range(10)]
    frames += [pointing_frame(boxes=boxes, center=WRIST, angle_deg=ANGLE)] * 22
    frames += [draw_boxes(np.full((480, 640, 3), 60, np.uint8), boxes)] * rest_after
    for frame in frames:
        writer.write(frame)
    writer.release()
    dets = folder / "detections.json"
    dets.write_text(json.dumps({"width": 640, "height": 480, "frames": [
        [{"label": "cup", "bbox": list(CUP), "id": 1},
         {"label": "book", "bbox": list(BOOK), "id": 2}]] * len(frames)}))
    return path, dets


if __name__ == "__main__":
    import sys

    out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    out.mkdir(parents=True, exist_ok=True)
    print(*write_pointing_video(out, rest_after=60))
