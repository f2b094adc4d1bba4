"""The video perception provider: a camera index or a video file in, pointing updates out.

It implements `PerceptionProvider` (dialog_agent/perception/base.py): the dialog manager
polls it with the current time and gets the newest pointing update not yet returned. For a
video file, `poll(now)` processes the frames whose timestamps (from the first poll) have
passed, so a file replays at its own speed; for a camera, each poll processes the newest
frame. Per frame: keypoints (mediapipe by default), then the `PointingPipeline`; the
object detector runs only during the hold phase.

Nothing here may crash the dialog: a source that cannot be opened is a `VideoSourceError`
when the provider is built (the caller shows one line); a failure while running (a frame
that cannot be decoded, an estimator error) ends the stream and is kept in `error`,
and the provider then simply reports no pointing.
"""
from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Sequence

from dialog_agent.cache import SeenObject
from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.video.detectors import Detection, Detector, FileDetections
from dialog_agent.perception.video.gesture import GestureConfig
from dialog_agent.perception.video.keypoints import Keypoints, KeypointSource
from dialog_agent.perception.video.pipeline import FrameReport, GestureResult, PointingPipeline
from dialog_agent.perception.video.voting import ConsensusConfig


class VideoSourceError(RuntimeError):
    """The camera or video cannot be used; the message names it."""


def _cv2():
    try:
        import cv2
    except ImportError:
        raise VideoSourceError('OpenCV is not installed: pip install "dialog-agent[vision]"') from None
    return cv2


def parse_source(text: str) -> int | str:
    """'0' -> camera 0; anything else is a file path."""
    return int(text) if text.strip().isdigit() else text


@dataclass
class ProcessedFrame:
    """One frame as read (BGR, for annotation) and what the pipeline made of it."""

    bgr: Any
    keypoints: Keypoints
    report: FrameReport
    time: float  # seconds from the start of the stream


class VideoProvider:
    def __init__(
        self,
        source: int | str,
        method: str = "forefinger",
        margin: float = 0.0,
        detector: Detector | None = None,
        keypoints: KeypointSource | None = None,
        early_updates: bool = False,
        frame_dir: str | Path | None = None,
        gesture: GestureConfig | None = None,
        consensus: ConsensusConfig | None = None,
        detect_every: int = 1,
        hand_model: int = 1,
    ) -> None:
        cv2 = _cv2()
        self.hand_model = hand_model
        self.source = source
        self.is_camera = isinstance(source, int)
        if not self.is_camera and not Path(source).is_file():
            raise VideoSourceError(f"video file {source} does not exist")
        self._cap = cv2.VideoCapture(source)
        if not self._cap.isOpened():
            self._cap.release()
            what = f"camera {source}" if self.is_camera else f"video file {source}"
            raise VideoSourceError(f"{what} cannot be opened (not a camera / not a readable video)")
        ok, first = self._cap.read()
        if not ok or first is None:
            self._cap.release()
            what = f"camera {source}" if self.is_camera else f"video file {source}"
            raise VideoSourceError(f"{what} gives no frames")
        self._pending: Any = first
        self.height, self.width = first.shape[:2]
        fps = float(self._cap.get(cv2.CAP_PROP_FPS) or 0.0)
        self.fps = fps if 1.0 <= fps <= 240.0 else 30.0
        count = int(self._cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0)
        self.frame_count = count if count > 0 and not self.is_camera else None
        if isinstance(detector, FileDetections):
            detector.check_video(self.frame_count, self.width, self.height)  # raises DetectionsError
        self.detector = detector
        self._keypoints = keypoints
        self.early_updates = early_updates
        self.pipeline = PointingPipeline(
            self.width, self.height, method=method, margin=margin,
            gesture=gesture or GestureConfig(fps=self.fps), consensus=consensus,
            detect_every=detect_every,
        )
        # Frames of published gestures are written here for the clarifier; a directory we made
        # ourselves is removed again by close().
        self._owns_frame_dir = not frame_dir
        self._frame_dir = Path(frame_dir) if frame_dir else Path(tempfile.mkdtemp(prefix="dialog-agent-frames-"))
        self._frame_dir.mkdir(parents=True, exist_ok=True)
        self._index = -1
        self._t0: float | None = None
        self._now: float | None = None  # time of the latest poll (camera updates use it)
        self._updates: list[PointingUpdate] = []
        self._delivered = 0
        self._objects: list[SeenObject] = []
        self._image: str | None = None
        self.ended = False
        self.error: str | None = None
        self.state = "no person"  # "no person" | "no pointing" | "pointing"

    # ------------------------------------------------------------ PerceptionProvider
    def objects(self) -> Sequence[SeenObject]:
        return list(self._objects)

    def image_path(self) -> str | None:
        return self._image

    def poll(self, now: float) -> PointingUpdate | None:
        if self._t0 is None:
            self._t0 = now
        self._now = now
        if not self.ended:
            try:
                if self.is_camera:
                    self._process_next()
                else:
                    while not self.ended and (self._index + 1) / self.fps <= now - self._t0:
                        self._process_next()
            except Exception as error:  # noqa: BLE001 - a broken stream must not end the dialog
                self._end(f"stopped at frame {self._index + 1}: {error}")
        if self._delivered >= len(self._updates):
            return None
        self._delivered = len(self._updates)
        return self._updates[-1]

    # ------------------------------------------------------------ offline use
    def frames(self) -> Iterator[ProcessedFrame]:
        """Every frame of a video file, processed (for `dialog-agent point`)."""
        while not self.ended:
            processed = self._process_next()
            if processed is not None:
                yield processed

    def updates(self) -> list[PointingUpdate]:
        return list(self._updates)

    def close(self) -> None:
        """Release the video and the estimator; remove the frame directory if we made it
        (a `frame_dir` the caller gave is left as it is)."""
        self._cap.release()
        if self._keypoints is not None and hasattr(self._keypoints, "close"):
            self._keypoints.close()
        if self._owns_frame_dir:
            shutil.rmtree(self._frame_dir, ignore_errors=True)

    # ------------------------------------------------------------ internals
    def keypoint_source(self) -> KeypointSource:
        if self._keypoints is None:
            from dialog_agent.perception.video.keypoints import MediapipeKeypoints

            try:
                self._keypoints = MediapipeKeypoints(video=True, hand_model_complexity=self.hand_model)
            except RuntimeError as error:  # mediapipe missing
                raise VideoSourceError(str(error)) from None
        return self._keypoints

    def _read(self) -> Any | None:
        if self._pending is not None:
            frame, self._pending = self._pending, None
            return frame
        ok, frame = self._cap.read()
        return frame if ok else None

    def _end(self, error: str | None = None) -> None:
        if self.ended:
            return
        self.ended = True
        self.error = error
        last = self.pipeline.finish()
        if last is not None:
            self._publish(last, None, (self._index + 1) / self.fps)
        self.state = "no pointing" if self.state == "pointing" else self.state

    def _process_next(self) -> ProcessedFrame | None:
        bgr = self._read()
        if bgr is None:
            self._end()
            return None
        if bgr.shape[:2] != (self.height, self.width):
            raise VideoSourceError(f"frame {self._index + 1} is {bgr.shape[1]}x{bgr.shape[0]}, "
                                   f"the stream started at {self.width}x{self.height}")
        self._index += 1
        t = self._index / self.fps
        rgb = bgr[..., ::-1].copy()
        keypoints = self.keypoint_source()(rgb)
        index = self._index

        def detect() -> list[Detection]:
            return [] if self.detector is None else self.detector(rgb, index)

        report = self.pipeline.step(keypoints, detect)
        if report.detections:
            self._objects = [self._entry(d.id or 0, d.label, d.bbox, d.confidence, t) for d in report.detections]
        if not keypoints:
            self.state = "no person"
        elif report.phase.value == "hold":
            self.state = "pointing"
        else:
            self.state = "no pointing"
        if report.result is not None and (report.result.final or self.early_updates):
            self._publish(report.result, bgr, t)
        return ProcessedFrame(bgr, keypoints, report, t)

    def _entry(self, ident: int, label: str, bbox, score: float, t: float) -> SeenObject:
        return SeenObject(id=ident, label=label, bbox=tuple(float(v) for v in bbox),  # type: ignore[arg-type]
                          score=round(float(score), 4), last_seen=t, image=self._image)

    def _publish(self, result: GestureResult, bgr: Any | None, t: float) -> None:
        if bgr is not None:
            path = self._frame_dir / f"frame_{self._index:06d}.png"
            _cv2().imwrite(str(path), bgr)
            self._image = str(path)
        candidates = tuple(self._entry(c.id, c.label, c.bbox, c.score, t) for c in result.candidates)
        at = self._now if self.is_camera and self._now is not None else (self._t0 or 0.0) + t
        self._updates.append(PointingUpdate(at=at, pointing=True, candidates=candidates))
