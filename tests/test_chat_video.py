"""`chat --video FILE` / `--camera N`: the video pointing pipeline as the chat's perception,
with a live status line (issue 13 item 7).

The session tests replay a synthetic video with scripted keypoints on the chat's fake clock
(no mediapipe, deterministic); one end-to-end test runs `dialog-agent chat --video` on a
drawn hand that the real mediapipe recognises. There is no camera here: opening one must
fail with one line.
"""
from __future__ import annotations

import builtins
import re
import threading

import pytest

cv2 = pytest.importorskip("cv2")
np = pytest.importorskip("numpy")

from PIL import Image  # noqa: E402
from pointing_support import clean_pointing, write_pointing_video  # noqa: E402
from test_chat import make_session  # noqa: E402
from test_pointing_video import Scripted  # noqa: E402

from cli.main import main  # noqa: E402
from dialog_agent.chat.live_perception import (LivePerception, open_video, status_text,  # noqa: E402
                                               use_provider)
from dialog_agent.chat.picture import write_picture  # noqa: E402

SEQ = clean_pointing(1, seed=21)[0]


@pytest.fixture(scope="module")
def video(tmp_path_factory):
    return write_pointing_video(tmp_path_factory.mktemp("chat_video"), SEQ)


def live_session(video, tmp_path):
    path, dets = video
    session, console, clock = make_session("two_cups")
    provider = open_video(str(path), detections=str(dets), keypoints=Scripted(SEQ.frames),
                          frame_dir=tmp_path)
    use_provider(session, provider)
    return session, console, clock, LivePerception(session, provider, "video_pointing")


def play(live, clock, seconds: float) -> list[str]:
    """Tick the live perception along the chat clock; the status lines in order."""
    seen = []
    for _ in range(int(seconds * 30)):
        clock.now += 1 / 30
        live.tick()
        if not seen or seen[-1] != live.status:
            seen.append(live.status)
    return seen


def test_the_status_line_follows_the_video_and_names_the_pointed_object(video, tmp_path):
    session, console, clock, live = live_session(video, tmp_path)
    statuses = play(live, clock, len(SEQ.frames) / 30 + 1)
    assert statuses[0] in ("no person in view", "not pointing")
    assert "pointing..." in statuses
    pointed = [s for s in statuses if s.startswith("pointing at: ")]
    assert pointed and re.match(rf"pointing at: {SEQ.target_label} \(0\.\d\d\)", pointed[0])
    assert statuses[-1].endswith("(video ended)")
    assert pointed[0] in console.export_text()  # printed for the user, not just kept
    live.stop()


def test_a_request_after_the_gesture_is_grounded_on_what_the_video_showed(video, tmp_path):
    session, console, clock, live = live_session(video, tmp_path)
    play(live, clock, len(SEQ.frames) / 30 + 1)
    console.export_text(clear=True)
    session.handle("bring me that")
    text = console.export_text()
    update = live.provider.updates()[-1]
    if len(update.candidates) == 1:
        assert f"grounded object: #{update.candidates[0].id} {SEQ.target_label}" in text
    else:
        assert "robot>" in text  # several on the line: the robot asks
    live.stop()


def test_point_and_scene_are_off_and_say_why(video, tmp_path):
    session, console, clock, live = live_session(video, tmp_path)
    assert live.intercepts("/point 1") and live.intercepts("/scene two_cups")
    assert not live.intercepts("/state") and not live.intercepts("bring me that")
    assert "/point is off while pointing comes from the video or camera." in console.export_text()
    live.stop()


def test_the_picture_is_the_gesture_frame_with_the_detected_boxes(video, tmp_path):
    session, console, clock, live = live_session(video, tmp_path)
    play(live, clock, len(SEQ.frames) / 30 + 1)
    path = write_picture(live.snapshot(), tmp_path / "live.png")
    with Image.open(path) as png:
        image = png.convert("RGB")
    assert image.size == (640, 480)
    chosen = live.provider.updates()[-1].candidates[0]
    x1, y1, x2, y2 = (int(v) for v in chosen.bbox)
    assert image.getpixel((x1, (y1 + y2) // 2)) == (255, 210, 0)  # the pointed box, drawn
    live.stop()


def test_the_background_thread_polls_by_itself(video, tmp_path):
    session, console, clock, live = live_session(video, tmp_path)
    live.interval = 0.001

    def run_clock():
        while not live.provider.ended:
            clock.now += 1 / 30
            threading.Event().wait(0.002)

    ticker = threading.Thread(target=run_clock, daemon=True)
    ticker.start()
    live.start()
    ticker.join(30)
    live._thread.join(30)
    assert live.status and live.status.endswith("(video ended)")
    live.stop()


# ----------------------------------------------------------------- the command

def test_a_camera_that_cannot_be_opened_is_one_line(capfd):
    assert main(["chat", "--camera", "97"]) == 2
    err = capfd.readouterr().err.strip().splitlines()
    assert err == ["dialog-agent chat: error: --camera 97: camera 97 cannot be opened "
                   "(not a camera / not a readable video)"]


@pytest.mark.parametrize("argv, message", [
    (["--video", "/nonexistent/clip.mp4"], "--video /nonexistent/clip.mp4: video file "
     "/nonexistent/clip.mp4 does not exist"),
    (["--detections", "d.json"], "--detections and --weights need --video FILE or --camera N"),
])
def test_video_option_errors_are_one_line(argv, message, capfd):
    assert main(["chat", *argv]) == 2
    assert capfd.readouterr().err.strip() == f"dialog-agent chat: error: {message}"


def test_chat_video_end_to_end_with_mediapipe(tmp_path, monkeypatch, capsys):
    pytest.importorskip("mediapipe")
    from chat_video_support import write_pointing_video
    from test_chat import FakeNLU

    path, dets = write_pointing_video(tmp_path)
    monkeypatch.setattr("dialog_agent.chat.app._load_nlu", lambda model, threads=1, domain=None: FakeNLU())
    lines = iter(["bring me that"])

    def typed(prompt=""):
        for thread in threading.enumerate():  # the user waits until the video has played
            if thread.name == "live-perception":
                thread.join(60)
        try:
            return next(lines)
        except StopIteration:
            raise EOFError from None

    monkeypatch.setattr(builtins, "input", typed)
    code = main(["chat", "--video", str(path), "--detections", str(dets),
                 "--picture-dir", str(tmp_path / "pictures"), "--image-protocol", "none"])
    out = capsys.readouterr().out
    assert code == 0
    assert f"Perception: video {path}" in out
    assert "pointing at: cup (0." in out
    assert "carry #cup" in out and "grounded object: #1 cup" in out
    assert (tmp_path / "pictures" / "video_pointing.png").is_file()



