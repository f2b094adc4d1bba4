"""The real mediapipe path (vision extra) on frames drawn by code and on matplotlib's photo.

mediapipe 0.10.14 finds the hand that dialog_agent.perception.video.render draws and puts
the index landmarks along the drawn finger, so the whole chain -- estimator, line, box
hits, gesture timing, provider, `dialog-agent point` -- runs on known geometry.
"""
import json
from pathlib import Path

import pytest

mp = pytest.importorskip("mediapipe")
cv2 = pytest.importorskip("cv2")
np = pytest.importorskip("numpy")

from cli.main import main  # noqa: E402
from dialog_agent.perception.video.geometry import angle_between, cast_to_border, segment_near_box  # noqa: E402
from dialog_agent.perception.video.keypoints import MediapipeKeypoints  # noqa: E402
from dialog_agent.perception.video.pipeline import PointingPipeline  # noqa: E402
from dialog_agent.perception.video.pointing_lines import pointing_line  # noqa: E402
from dialog_agent.perception.video.render import draw_boxes, index_axis, pointing_frame  # noqa: E402

WRIST, ANGLE = (320.0, 300.0), -30.0
TIP, DIRECTION = index_axis(WRIST, 35.0, ANGLE)
TARGET = (TIP[0] + 110 * DIRECTION[0] - 25, TIP[1] + 110 * DIRECTION[1] - 25,
          TIP[0] + 110 * DIRECTION[0] + 25, TIP[1] + 110 * DIRECTION[1] + 25)
ELSEWHERE = (480.0, 60.0, 540.0, 120.0)


@pytest.fixture(scope="module")
def still_estimator():
    source = MediapipeKeypoints(video=False)
    yield source
    source.close()


def rgb(bgr):
    return bgr[..., ::-1].copy()


def test_a_frame_without_a_person_gives_no_keypoints_and_no_pointing(still_estimator):
    frame = draw_boxes(np.full((480, 640, 3), 60, np.uint8), [TARGET, ELSEWHERE])
    keypoints = still_estimator(rgb(frame))
    assert not keypoints
    pipe = PointingPipeline(640, 480)
    reports = [pipe.step(keypoints, lambda: pytest.fail("detector must not run")) for _ in range(10)]
    assert all(r.phase.value == "idle" and r.result is None for r in reports)
    assert pipe.finish() is None


def test_mediapipe_finds_the_drawn_hand_and_its_index_direction(still_estimator):
    frame = pointing_frame(boxes=[TARGET, ELSEWHERE], center=WRIST, angle_deg=ANGLE)
    keypoints = still_estimator(rgb(frame))
    sides = [s for s in ("left", "right") if keypoints.has_hand(s)]
    assert len(sides) == 1
    line = pointing_line(keypoints, "forefinger", sides[0])
    assert line is not None and line.confidence > 0.5
    assert angle_between(line.ray.direction, DIRECTION) < 8.0
    start, end = cast_to_border(line.ray, 640, 480)
    assert segment_near_box(start, end, TARGET) and not segment_near_box(start, end, ELSEWHERE)


def test_mediapipe_pose_on_a_photo_shipped_with_matplotlib(still_estimator):
    matplotlib = pytest.importorskip("matplotlib")
    photo = Path(matplotlib.get_data_path()) / "sample_data" / "grace_hopper.jpg"
    if not photo.is_file():
        pytest.skip("matplotlib sample data not installed")
    keypoints = still_estimator(rgb(cv2.imread(str(photo))))
    for name in ("nose", "left_eye", "right_eye", "left_shoulder", "right_shoulder"):
        assert keypoints.confidence(name) > 0.5, name
    nose, left, right = keypoints.get("nose"), keypoints.get("left_shoulder"), keypoints.get("right_shoulder")
    assert right[0] < nose[0] < left[0]  # a person facing the camera: their right on the image's left
    assert nose[1] < min(left[1], right[1])


def test_point_command_recognises_the_drawn_gesture_with_mediapipe(tmp_path, capsys):
    path = tmp_path / "hand.mp4"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 30.0, (640, 480))
    boxes = [TARGET, ELSEWHERE]
    frames = [pointing_frame(boxes=boxes, center=(WRIST[0], WRIST[1] + 8 * (10 - i)), angle_deg=ANGLE)
              for i in range(10)]  # the hand comes up ...
    frames += [pointing_frame(boxes=boxes, center=WRIST, angle_deg=ANGLE)] * 22  # ... holds ...
    frames += [draw_boxes(np.full((480, 640, 3), 60, np.uint8), boxes)] * 8  # ... and is gone
    for frame in frames:
        writer.write(frame)
    writer.release()
    dets = tmp_path / "dets.json"
    dets.write_text(json.dumps({"width": 640, "height": 480, "frames": [
        [{"label": "cup", "bbox": list(TARGET)}, {"label": "book", "bbox": list(ELSEWHERE)}]] * len(frames)}))
    assert main(["point", str(path), "--detections", str(dets), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["gestures"]) == 1
    assert [c["label"] for c in data["gestures"][0]["candidates"]] == ["cup"]


def test_hands_run_only_when_a_gesture_is_possible():
    source = MediapipeKeypoints.__new__(MediapipeKeypoints)  # the rule only, no models
    source.hands_only_when_raised = True
    hanging = {"left_shoulder": (300, 200, 0.9), "right_shoulder": (200, 200, 0.9),
               "left_wrist": (310, 380, 0.9), "right_wrist": (190, 380, 0.9)}
    assert not source._hands_needed(hanging)
    raised = dict(hanging, right_wrist=(60, 250, 0.9))
    assert source._hands_needed(raised)
    assert source._hands_needed(dict(hanging, left_wrist=(310, 380, 0.1)))  # unsure: look
    assert source._hands_needed({})  # no body (a close-up of a hand): look
