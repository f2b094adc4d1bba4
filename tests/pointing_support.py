"""Shared helpers for the pointing tests: noise-free synthetic sequences, and a video file of one."""
import json
from pathlib import Path

from dialog_agent.perception.video.synthetic import NoiseConfig, generate

CLEAN = NoiseConfig(
    body_sigma=0.0, hand_sigma=0.0, aim_sigma_deg=0.0, finger_sigma_deg=0.0, wrist_sigma_deg=0.0,
    low_confidence_p=0.0, hand_dropout_p=0.0, box_sigma=0.0, box_miss_p=0.0,
    same_line_p=0.0, near_line_p=0.0, same_label_p=0.0,
)


def clean_pointing(n: int = 6, seed: int = 5):
    return [s for s in generate(n, seed=seed, non_pointing=0, noise=CLEAN)]


def clean_non_pointing(count: int = 10, seed: int = 5):
    return generate(0, seed=seed, non_pointing=count, noise=CLEAN)


def write_pointing_video(folder: Path, seq) -> tuple[Path, Path]:
    """An mp4 with one frame per frame of `seq` (its objects drawn as boxes) and the JSON of
    its per-frame detections beside it: what `--video FILE --detections FILE` read."""
    import cv2
    import numpy as np

    path = folder / "pointing.mp4"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 30.0, (640, 480))
    assert writer.isOpened()
    for _ in seq.frames:
        frame = np.full((480, 640, 3), 50, np.uint8)
        for obj in seq.objects:
            x1, y1, x2, y2 = map(int, obj.bbox)
            cv2.rectangle(frame, (x1, y1), (x2, y2), (0, 0, 200), -1)
        writer.write(frame)
    writer.release()
    dets = folder / "dets.json"
    dets.write_text(json.dumps({"width": 640, "height": 480, "frames": [
        [{"label": d.label, "bbox": list(d.bbox), "id": d.id} for d in frame] for frame in seq.detections]}))
    return path, dets
