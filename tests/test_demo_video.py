"""`dialog-agent demo-video` writes a video the chat can play, with detections that match
it; `chat --video` without detections warns that no object can be hit."""
from __future__ import annotations

import pytest
from rich.console import Console

from cli.main import main


def test_demo_video_writes_a_playable_video_and_matching_detections(tmp_path, capsys):
    cv2 = pytest.importorskip("cv2")
    from dialog_agent.perception.video.demo import GESTURES, WIDTH, HEIGHT, demo_frames
    from dialog_agent.perception.video.detectors import FileDetections
    from dialog_agent.perception.video.geometry import ray_through, segment_hits_box, cast_to_border
    from dialog_agent.perception.video.render import index_axis

    assert main(["demo-video", "--out", str(tmp_path / "demo")]) == 0
    out = capsys.readouterr().out
    video, detections = tmp_path / "demo" / "demo_pointing.mp4", tmp_path / "demo" / "demo_detections.json"
    assert f"try: dialog-agent chat --video {video} --detections {detections}" in out
    capture = cv2.VideoCapture(str(video))
    frames = int(capture.get(cv2.CAP_PROP_FRAME_COUNT))
    size = (int(capture.get(cv2.CAP_PROP_FRAME_WIDTH)), int(capture.get(cv2.CAP_PROP_FRAME_HEIGHT)))
    capture.release()
    assert (frames, size) == (len(demo_frames()), (WIDTH, HEIGHT))
    boxes = FileDetections(detections)
    boxes.check_video(frames, WIDTH, HEIGHT)  # raises when they do not fit the video
    seen = {d.label: d.bbox for d in boxes(None, 0)}
    assert sorted(seen) == ["book", "bottle", "cup"]
    for gesture in GESTURES:  # each index finger's line runs into its object, not the others
        tip, direction = index_axis(gesture.wrist, 35.0, gesture.angle_deg)
        start, end = cast_to_border(ray_through(tip, (tip[0] + direction[0], tip[1] + direction[1])),
                                    WIDTH, HEIGHT)
        hit = [label for label, box in seen.items() if segment_hits_box(start, end, box)]
        assert hit == [gesture.label]


def test_a_video_without_detections_warns_that_nothing_can_be_hit(monkeypatch):
    from dialog_agent.chat import live_perception, media
    from dialog_agent.chat.options import ChatOptions

    monkeypatch.setattr(live_perception, "open_video", lambda source, **options: object())
    console = Console(record=True, width=300, color_system=None)
    media.open_live(console, ChatOptions(video="clip.mp4"))
    assert ("Warning: --video without --detections FILE or --weights FILE finds no objects"
            in console.export_text(clear=True))
    media.open_live(console, ChatOptions(video="clip.mp4", detections="d.json"))
    assert "Warning" not in console.export_text()
