"""Detections from a per-frame JSON file, the YOLO detector's refusals, box identities."""
import json

import pytest

from dialog_agent.perception.video.detectors import (
    BoxTracker, Detection, DetectionsError, FileDetections, UltralyticsDetector,
)


def write(tmp_path, data, name="dets.json"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def test_frames_as_a_list_or_a_sparse_mapping(tmp_path):
    as_list = FileDetections(write(tmp_path, {"frames": [[{"label": "cup", "bbox": [1, 2, 30, 40]}], []]}))
    assert as_list(None, 0) == [Detection("cup", (1.0, 2.0, 30.0, 40.0), 1.0, None)]
    assert as_list(None, 1) == [] and as_list(None, 7) == []
    sparse = FileDetections(write(tmp_path, {"width": 640, "height": 480, "frames": {
        "12": [{"label": "apple", "bbox": [5, 5, 9, 9], "score": 0.5, "id": 3}]}}))
    assert sparse(None, 12)[0].id == 3 and sparse(None, 12)[0].confidence == 0.5
    assert sparse(None, 11) == [] and sparse.calls == 3


@pytest.mark.parametrize("content, message", [
    ("{not json", ":1: not valid JSON"),
    ({"objects": []}, "'frames'"),
    ({"frames": [[{"bbox": [0, 0, 1, 1]}]]}, "frame 0 object 0: missing or empty 'label'"),
    ({"frames": [[{"label": "cup", "bbox": [0, 0, 1]}]]}, "bbox must be [x1, y1, x2, y2]"),
    ({"frames": [[{"label": "cup", "bbox": [5, 0, 1, 1]}]]}, "x1 <= x2"),
    ({"frames": [[{"label": "cup", "bbox": [0, 0, 1, 1], "score": 3}]]}, "'score'"),
    ({"frames": {"seven": []}}, "frame key 'seven'"),
    ({"frames": [], "width": -4}, "'width'"),
])
def test_bad_files_name_the_file_and_the_place(tmp_path, content, message):
    path = write(tmp_path, content)
    with pytest.raises(DetectionsError) as info:
        FileDetections(path)
    assert message in str(info.value) and str(path) in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(DetectionsError, match="does not exist"):
        FileDetections(tmp_path / "nope.json")


def test_a_file_for_another_video_is_refused(tmp_path):
    dets = FileDetections(write(tmp_path, {"width": 320, "height": 240, "frames": [[]]}))
    with pytest.raises(DetectionsError, match="320x240"):
        dets.check_video(10, 640, 480)
    long = FileDetections(write(tmp_path, {"frames": {"50": []}}))
    with pytest.raises(DetectionsError, match="frame 50, the video has only 10 frames"):
        long.check_video(10, 640, 480)
    outside = FileDetections(write(tmp_path, {"frames": [[{"label": "cup", "bbox": [600, 10, 700, 50]}]]}))
    with pytest.raises(DetectionsError, match="outside"):
        outside.check_video(10, 640, 480)
    FileDetections(write(tmp_path, {"frames": {"9": []}})).check_video(10, 640, 480)  # fits


def test_yolo_weights_missing_or_pickled_are_refused(tmp_path):
    with pytest.raises(DetectionsError, match="does not exist"):
        UltralyticsDetector(tmp_path / "yolov8n.onnx")
    pickled = tmp_path / "yolov8n.pt"
    pickled.write_bytes(b"\x80\x04")
    with pytest.raises(DetectionsError, match="onnx"):
        UltralyticsDetector(pickled)


def test_tracker_keeps_ids_of_the_same_object_across_frames():
    track = BoxTracker()
    first = track([Detection("cup", (0, 0, 10, 10)), Detection("cup", (50, 50, 60, 60))])
    moved = track([Detection("cup", (51, 51, 61, 61)), Detection("cup", (1, 0, 11, 10)),
                   Detection("bowl", (0, 0, 10, 10))])
    assert moved[0].id == first[1].id and moved[1].id == first[0].id
    assert moved[2].id not in {first[0].id, first[1].id}  # other label: a new object
