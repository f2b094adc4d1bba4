"""Body and hand keypoints of the person in a frame, behind a small interface.

Everything downstream (pointing lines, gesture timing) reads named points from a
`Keypoints` object, so any estimator that can name its points (OpenPose, a YOLO pose
model, the synthetic benchmark) can replace mediapipe by implementing `KeypointSource`.

Names are anatomical (the person's own left/right): body points `nose`, `left_eye`,
`right_shoulder`, `right_elbow`, `right_wrist`, `left_hip`, ...; hand points
`right_hand_index_tip`, `left_hand_wrist`, ... (the 21 mediapipe hand landmarks).
"""
from __future__ import annotations

import math
import os
import sys
import warnings
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Iterator, Mapping, Protocol

from dialog_agent.perception.video.geometry import Point

SIDES = ("left", "right")
RAISED_DEG = 15.0  # arm angle from hanging straight down above which hands are looked for

# mediapipe Pose landmark index -> our name (only the points the pointing lines use).
POSE_POINTS = {
    0: "nose",
    2: "left_eye",
    5: "right_eye",
    11: "left_shoulder",
    12: "right_shoulder",
    13: "left_elbow",
    14: "right_elbow",
    15: "left_wrist",
    16: "right_wrist",
    23: "left_hip",
    24: "right_hip",
}

# mediapipe Hands landmark order (21 points).
HAND_POINTS = (
    "wrist",
    "thumb_cmc", "thumb_mcp", "thumb_ip", "thumb_tip",
    "index_mcp", "index_pip", "index_dip", "index_tip",
    "middle_mcp", "middle_pip", "middle_dip", "middle_tip",
    "ring_mcp", "ring_pip", "ring_dip", "ring_tip",
    "pinky_mcp", "pinky_pip", "pinky_dip", "pinky_tip",
)  # fmt: skip


@dataclass(frozen=True)
class Keypoints:
    """Named image points (x, y in pixels, confidence 0..1) of one person in one frame."""

    points: Mapping[str, tuple[float, float, float]] = field(default_factory=dict)

    def get(self, name: str, min_confidence: float = 0.0) -> Point | None:
        """The point, or None when it is missing or less confident than `min_confidence`."""
        point = self.points.get(name)
        if point is None or point[2] < min_confidence:
            return None
        return point[0], point[1]

    def confidence(self, name: str) -> float:
        point = self.points.get(name)
        return 0.0 if point is None else point[2]

    def has_hand(self, side: str) -> bool:
        return f"{side}_hand_wrist" in self.points

    def __bool__(self) -> bool:
        return bool(self.points)


NO_KEYPOINTS = Keypoints()


class KeypointSource(Protocol):
    """Turns one RGB frame (H x W x 3 uint8 array) into the keypoints of the person in it."""

    def __call__(self, rgb_frame: Any) -> Keypoints:
        ...

    def close(self) -> None:
        ...


def _distance(a: Point, b: Point) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


@contextmanager
def _stderr_silenced() -> Iterator[None]:
    """Send file descriptor 2 to /dev/null for a moment: mediapipe's C++ side prints
    set-up chatter (XNNPACK delegate, feedback tensors) that no environment variable
    turns off, and the CLI should print only what it means to."""
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):  # no real stderr (embedded use): nothing to silence
        yield
        return
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 2)
            yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


class MediapipeKeypoints:
    """mediapipe 0.10.14 `solutions` Pose + Hands (the models ship inside the wheel).

    Hands are given a side by the nearest pose wrist when a body is seen -- Constantin et al. found
    handedness classifiers unreliable -- and by mediapipe's handedness otherwise. mediapipe
    labels handedness as if the image were mirrored (a selfie camera); set `mirrored=False`
    (the default) for an ordinary camera or video and the labels are swapped back.
    Pose must use model_complexity=1: only that model is in the wheel (the others would be
    downloaded, and there is no network).
    """

    def __init__(
        self,
        use_pose: bool = True,
        use_hands: bool = True,
        video: bool = True,
        mirrored: bool = False,
        hand_model_complexity: int = 1,
        min_detection_confidence: float = 0.5,
        hands_only_when_raised: bool = True,
    ) -> None:
        try:
            import mediapipe as mp  # noqa: F401  (heavy; optional extra)
        except ImportError as error:  # pragma: no cover - depends on the install
            raise RuntimeError(
                'mediapipe is not installed: pip install "dialog-agent[vision]"'
            ) from error
        solutions = mp.solutions
        self.mirrored = mirrored
        self.hands_only_when_raised = hands_only_when_raised
        self.hand_runs = 0
        self._quiet_frames = 1  # mediapipe logs its graph set-up on stderr at the first frame
        with _stderr_silenced():
            self._build(solutions, use_pose, use_hands, video, hand_model_complexity, min_detection_confidence)
            self._warm_up()

    def _warm_up(self) -> None:
        """Run both graphs once on a black frame: their threads start and log now (into the
        silenced stderr) instead of a moment later, over whatever the program prints next
        (the chat's prompt)."""
        import numpy as np

        black = np.zeros((256, 256, 3), np.uint8)
        for graph in (self._pose, self._hands):
            if graph is not None:
                graph.process(black)

    def _build(self, solutions: Any, use_pose: bool, use_hands: bool, video: bool,
               hand_model_complexity: int, min_detection_confidence: float) -> None:
        self._pose = (
            solutions.pose.Pose(
                static_image_mode=not video,
                model_complexity=1,
                min_detection_confidence=min_detection_confidence,
            )
            if use_pose
            else None
        )
        self._hands = (
            solutions.hands.Hands(
                static_image_mode=not video,
                max_num_hands=2,
                model_complexity=hand_model_complexity,
                min_detection_confidence=min_detection_confidence,
            )
            if use_hands
            else None
        )

    def __call__(self, rgb_frame: Any) -> Keypoints:
        with warnings.catch_warnings():
            # mediapipe 0.10.14 calls a protobuf API that protobuf 4.25 marks deprecated
            warnings.filterwarnings("ignore", message="SymbolDatabase.GetPrototype", category=UserWarning)
            if self._quiet_frames > 0:
                self._quiet_frames -= 1
                with _stderr_silenced():
                    return self._estimate(rgb_frame)
            return self._estimate(rgb_frame)

    def _estimate(self, rgb_frame: Any) -> Keypoints:
        height, width = rgb_frame.shape[:2]
        points: dict[str, tuple[float, float, float]] = {}
        if self._pose is not None:
            result = self._pose.process(rgb_frame)
            if result.pose_landmarks is not None:
                landmarks = result.pose_landmarks.landmark
                for index, name in POSE_POINTS.items():
                    mark = landmarks[index]
                    points[name] = (mark.x * width, mark.y * height, float(mark.visibility))
        if self._hands is not None and self._hands_needed(points):
            self.hand_runs += 1
            result = self._hands.process(rgb_frame)
            hands = result.multi_hand_landmarks or []
            labels = result.multi_handedness or []
            taken: set[str] = set()
            for marks, handedness in zip(hands, labels):
                category = handedness.classification[0]
                pixels = [(m.x * width, m.y * height) for m in marks.landmark]
                side = self._side_of(pixels[0], category.label, points, taken)
                if side is None:
                    continue
                taken.add(side)
                for name, (x, y) in zip(HAND_POINTS, pixels):
                    points[f"{side}_hand_{name}"] = (x, y, float(category.score))
        return Keypoints(points)

    def _hands_needed(self, body: Mapping[str, tuple[float, float, float]]) -> bool:
        """Hands cost as much as Pose; like the detector of Constantin et al. they need to run only when
        a gesture is possible: no body seen (a close-up of a hand), or a wrist lifted away
        from hanging down (the gesture segmenter's own precondition)."""
        if not self.hands_only_when_raised or "left_shoulder" not in body:
            return True
        for side in SIDES:
            shoulder, wrist = body.get(f"{side}_shoulder"), body.get(f"{side}_wrist")
            if shoulder is None or wrist is None or min(shoulder[2], wrist[2]) < 0.3:
                return True  # an arm we cannot see might be pointing
            dx, dy = wrist[0] - shoulder[0], wrist[1] - shoulder[1]
            if math.degrees(math.atan2(abs(dx), dy)) >= RAISED_DEG:
                return True
        return False

    def _side_of(
        self, hand_wrist: Point, label: str, body: Mapping[str, tuple[float, float, float]],
        taken: set[str],
    ) -> str | None:
        free = [side for side in SIDES if side not in taken]
        if not free:
            return None
        wrists = {s: body[f"{s}_wrist"] for s in free if f"{s}_wrist" in body}
        if wrists:
            return min(wrists, key=lambda s: _distance(hand_wrist, wrists[s][:2]))
        side = label.lower()
        if not self.mirrored:
            side = "left" if side == "right" else "right"
        return side if side in free else free[0]

    def close(self) -> None:
        for model in (self._pose, self._hands):
            if model is not None:
                model.close()
