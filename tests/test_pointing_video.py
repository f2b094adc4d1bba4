"""The video provider and `dialog-agent point` on small videos written here (needs OpenCV).

Keypoints come from a scripted source (the synthetic benchmark's trajectories) so these
tests check the provider's own work -- reading, timing, detector calls, seen objects,
bad input -- without mediapipe; test_pointing_mediapipe.py runs the real estimator.
"""
import json
from pathlib import Path

import pytest

cv2 = pytest.importorskip("cv2")
np = pytest.importorskip("numpy")

from pointing_support import clean_pointing, write_pointing_video  # noqa: E402

from cli.main import main  # noqa: E402
from dialog_agent.perception.video.detectors import DetectionsError, FileDetections  # noqa: E402
from dialog_agent.perception.video.keypoints import NO_KEYPOINTS  # noqa: E402
from dialog_agent.perception.video.provider import VideoProvider, VideoSourceError  # noqa: E402

SEQ = clean_pointing(1, seed=21)[0]


class Scripted:
    """A KeypointSource that replays prepared keypoints, one per frame."""

    def __init__(self, frames, fail_at=None):
        self.frames, self.i, self.fail_at = list(frames), 0, fail_at

    def __call__(self, rgb):
        if self.fail_at is not None and self.i == self.fail_at:
            raise RuntimeError("estimator exploded")
        kp = self.frames[self.i] if self.i < len(self.frames) else NO_KEYPOINTS
        self.i += 1
        return kp

    def close(self):
        pass


@pytest.fixture(scope="module")
def video(tmp_path_factory):
    return write_pointing_video(tmp_path_factory.mktemp("video"), SEQ)


def test_poll_replays_the_file_at_its_own_speed_and_reports_the_gesture(video, tmp_path):
    path, dets = video
    provider = VideoProvider(str(path), detector=FileDetections(dets), keypoints=Scripted(SEQ.frames),
                             frame_dir=tmp_path)
    assert provider.poll(100.0) is None  # t0: only frame 0 is due
    assert provider.objects() == []
    hold_end = SEQ.hold[1] / 30.0
    assert provider.poll(100.0 + hold_end - 0.2) is None  # still holding: nothing final yet
    update = None
    for step in range(1, 80):
        update = update or provider.poll(100.0 + hold_end + step / 30.0)
    assert update is not None and update.pointing
    assert SEQ.target_label in [c.label for c in update.candidates]
    assert update.at > 100.0 + hold_end - 0.2
    assert all(0.0 < c.score <= 1.0 for c in update.candidates)
    assert provider.image_path() and cv2.imread(provider.image_path()) is not None
    assert all(c.image == provider.image_path() for c in update.candidates)
    assert {o.label for o in provider.objects()} <= {o.label for o in SEQ.objects}
    assert provider.poll(1000.0) is None  # nothing new: returned once only
    assert provider.ended and provider.error is None
    provider.close()
    assert Path(provider.image_path()).exists()  # a frame_dir the caller gave is kept


def test_the_frame_directory_it_made_itself_is_removed_on_close(video):
    path, dets = video
    provider = VideoProvider(str(path), detector=FileDetections(dets), keypoints=Scripted(SEQ.frames))
    provider.poll(0.0)
    provider.poll(60.0)
    frame = Path(provider.image_path())
    assert frame.exists() and frame.parent.name.startswith("dialog-agent-frames-")
    provider.close()
    assert not frame.parent.exists()


def test_frames_without_a_person_are_a_no_pointing_state(video):
    path, dets = video
    detections = FileDetections(dets)
    provider = VideoProvider(str(path), detector=detections, keypoints=Scripted([]))
    assert provider.poll(0.0) is None and provider.poll(60.0) is None
    assert provider.state == "no person" and provider.ended
    assert detections.calls == 0  # no pointing, no detector
    provider.close()


def test_an_estimator_failure_ends_the_stream_without_raising(video):
    path, _ = video
    provider = VideoProvider(str(path), keypoints=Scripted(SEQ.frames, fail_at=5))
    assert provider.poll(0.0) is None
    assert provider.poll(30.0) is None
    assert provider.ended and "estimator exploded" in provider.error
    provider.close()


def test_bad_sources_are_clear_errors(tmp_path):
    with pytest.raises(VideoSourceError, match="does not exist"):
        VideoProvider(str(tmp_path / "missing.mp4"), keypoints=Scripted([]))
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(b"this is not a video" * 10)
    with pytest.raises(VideoSourceError, match="junk.mp4"):
        VideoProvider(str(junk), keypoints=Scripted([]))
    with pytest.raises(VideoSourceError, match="camera 97"):
        VideoProvider(97, keypoints=Scripted([]))


def test_detections_for_another_video_are_refused(video, tmp_path):
    path, _ = video
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps({"frames": {"5000": []}}))
    with pytest.raises(DetectionsError, match="5000"):
        VideoProvider(str(path), detector=FileDetections(wrong), keypoints=Scripted([]))


@pytest.mark.parametrize("argv, message", [
    (["point", "/nonexistent/video.mp4"], "does not exist"),
    (["point", "VIDEO", "--method", "elbow"], "--method"),
    (["point", "VIDEO", "--detections", "/nonexistent.json"], "does not exist"),
    (["point", "VIDEO", "--weights", "/nonexistent.onnx"], "does not exist"),
    (["point", "VIDEO", "--out", "/nonexistent/dir/out.mp4"], "--out"),
])
def test_point_command_bad_input_is_one_line(video, capsys, monkeypatch, argv, message):
    path, _ = video
    import dialog_agent.perception.video.provider as provider_module

    monkeypatch.setattr(provider_module.VideoProvider, "keypoint_source", lambda self: Scripted([]))
    argv = [str(path) if a == "VIDEO" else a for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


def test_point_command_writes_an_annotated_video(video, tmp_path, capsys, monkeypatch):
    path, dets = video
    import dialog_agent.perception.video.provider as provider_module

    source = Scripted(SEQ.frames)
    monkeypatch.setattr(provider_module.VideoProvider, "keypoint_source", lambda self: source)
    out = tmp_path / "annotated.mp4"
    assert main(["point", str(path), "--detections", str(dets), "--out", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["frames"] == len(SEQ.frames) and len(data["gestures"]) == 1
    assert SEQ.target_label in [c["label"] for c in data["gestures"][0]["candidates"]]
    capture = cv2.VideoCapture(str(out))
    assert int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) == len(SEQ.frames)
    capture.set(cv2.CAP_PROP_POS_FRAMES, (SEQ.hold[0] + SEQ.hold[1]) // 2)
    ok, frame = capture.read()
    capture.release()
    assert ok
    yellow = (frame[..., 0] < 90) & (frame[..., 1] > 200) & (frame[..., 2] > 200)
    assert yellow.sum() > 50  # the pointing line is drawn


def test_point_without_mediapipe_says_how_to_install_it(video, capsys, monkeypatch):
    path, _ = video
    monkeypatch.setitem(__import__("sys").modules, "mediapipe", None)
    assert main(["point", str(path)]) == 2
    assert "dialog-agent[vision]" in capsys.readouterr().err
