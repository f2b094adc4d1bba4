"""One frame at a time: keypoints -> phase -> line -> boxes met -> votes -> gesture result.

This is the whole pointing logic without any I/O, so the video provider, `dialog-agent
point` and the synthetic benchmark run exactly the same code. The object detector is a
callback that is only called during the hold phase (Constantin et al. run detection only once
pointing is decided), and at most every `detect_every` frames (boxes are reused between).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

from dialog_agent.perception.video.detectors import BoxTracker, Detection
from dialog_agent.perception.video.geometry import Point, cast_to_border, segment_near_box
from dialog_agent.perception.video.gesture import GestureConfig, GestureSegmenter, Phase
from dialog_agent.perception.video.keypoints import Keypoints
from dialog_agent.perception.video.pointing_lines import PointingLine, check_method, pointing_line
from dialog_agent.perception.video.scoring import default_eps, inverse_distance_scores
from dialog_agent.perception.video.voting import ConsensusConfig, TemporalConsensus, majority


@dataclass(frozen=True)
class Candidate:
    """A box the pointing line met, with its inverse-distance likelihood (0..1)."""

    id: int
    label: str
    bbox: tuple[float, float, float, float]
    score: float


@dataclass(frozen=True)
class GestureResult:
    """The answer for one pointing gesture. `final` is False for the early answer given
    when the temporal consensus is first reached during the hold."""

    frame: int  # frame index the answer was given at
    hold_start: int
    hold_frames: int
    side: str | None
    candidates: tuple[Candidate, ...]
    final: bool = True

    @property
    def labels(self) -> list[str]:
        return [c.label for c in self.candidates]


@dataclass
class FrameReport:
    """What happened in one frame (for annotation, logging and tests)."""

    index: int
    phase: Phase
    side: str | None
    line: PointingLine | None = None
    segment: tuple[Point, Point] | None = None
    detections: list[Detection] = field(default_factory=list)
    hits: list[int] = field(default_factory=list)  # ids of the boxes the line met
    result: GestureResult | None = None


NOTHING = -1  # the consensus key of a frame whose line met no box


class _Hold:
    """Votes collected during one hold phase."""

    def __init__(self, start: int, side: str | None) -> None:
        self.start = start
        self.side = side
        self.votes: list[list[int]] = []
        self.score_sum: dict[int, float] = {}
        self.boxes: dict[int, Detection] = {}
        self.consensus = False
        self.early_sent = False


class PointingPipeline:
    def __init__(
        self,
        width: int,
        height: int,
        method: str = "forefinger",
        margin: float = 0.0,
        gesture: GestureConfig | None = None,
        consensus: ConsensusConfig | None = None,
        detect_every: int = 1,
        eps: float | None = None,
    ) -> None:
        self.width, self.height = width, height
        self.method = check_method(method)
        self.margin = margin
        self.segmenter = GestureSegmenter(gesture)
        self.consensus = TemporalConsensus(consensus)
        self.detect_every = max(1, detect_every)
        self.eps = default_eps(width, height) if eps is None else eps
        self.tracker = BoxTracker()
        self.index = -1
        self.detector_calls = 0
        self._hold: _Hold | None = None
        self._boxes: list[Detection] = []
        self._last_detect = -(10**9)

    def step(self, keypoints: Keypoints | None, detect: Callable[[], Sequence[Detection]]) -> FrameReport:
        self.index += 1
        phase_step = self.segmenter.step(keypoints)
        report = FrameReport(self.index, phase_step.phase, phase_step.side)
        if phase_step.gesture_done or (self._hold is not None and phase_step.phase is not Phase.HOLD):
            report.result = self._close(phase_step.gesture_done, phase_step.hold_frames, phase_step.side)
        if phase_step.hold_started:
            self._hold = _Hold(self.index, phase_step.side)
            self.consensus.reset()
            self.tracker.reset()
            self._last_detect = -(10**9)
        if phase_step.phase is Phase.HOLD and self._hold is not None:
            early = self._vote(report, keypoints, phase_step.side, detect)
            report.result = report.result or early
        return report

    def finish(self) -> GestureResult | None:
        """The stream ended: close a hold still running."""
        phase_step = self.segmenter.flush()
        if self._hold is None:
            return None
        return self._close(phase_step.gesture_done, phase_step.hold_frames, phase_step.side)

    def _detect(self, detect: Callable[[], Sequence[Detection]]) -> list[Detection]:
        if self.index - self._last_detect >= self.detect_every:
            self._boxes = self.tracker(list(detect()))
            self._last_detect = self.index
            self.detector_calls += 1
        return self._boxes

    def _vote(
        self, report: FrameReport, keypoints: Keypoints | None, side: str | None,
        detect: Callable[[], Sequence[Detection]],
    ) -> GestureResult | None:
        hold = self._hold
        assert hold is not None
        line = pointing_line(keypoints, self.method, side) if keypoints and side else None
        if line is None:
            self.consensus.push(None, 0.0)  # no line this frame: an abstention
            return None
        boxes = self._detect(detect)
        report.line, report.detections = line, boxes
        segment = cast_to_border(line.ray, self.width, self.height)
        report.segment = segment
        if segment is not None:
            report.hits = [d.id for d in boxes if segment_near_box(segment[0], segment[1], d.bbox, self.margin)]  # type: ignore[misc]
        scores = inverse_distance_scores(line.ray, [d.bbox for d in boxes], self.eps)
        score_of = {d.id: sc for d, sc in zip(boxes, scores)}
        # the frame's answer for the consensus: the box the line met nearest its centre
        best = max(report.hits, key=lambda i: score_of[i], default=NOTHING)
        agreed = self.consensus.push(best, line.confidence)
        if line.confidence >= self.consensus.config.min_confidence:
            hold.votes.append(report.hits)
            for det in boxes:
                hold.score_sum[det.id] = hold.score_sum.get(det.id, 0.0) + score_of[det.id]  # type: ignore[index]
                hold.boxes[det.id] = det  # type: ignore[index]
        if agreed is None:
            return None
        hold.consensus = True
        if hold.early_sent:
            return None
        hold.early_sent = True
        return self._result(hold, majority(hold.votes), final=False, side=side,
                            frames=self.index - hold.start + 1)

    def _close(self, is_gesture: bool, hold_frames: int, side: str | None) -> GestureResult | None:
        hold, self._hold = self._hold, None
        if hold is None or not is_gesture or not hold.consensus or not hold.votes:
            return None
        ids = majority(hold.votes)
        return self._result(hold, ids, final=True, side=hold.side, frames=hold_frames)  # type: ignore[arg-type]

    def _result(self, hold: _Hold, ids: Sequence[int], final: bool, side: str | None, frames: int) -> GestureResult:
        n = max(len(hold.votes), 1)
        candidates = [
            Candidate(i, hold.boxes[i].label, hold.boxes[i].bbox, hold.score_sum.get(i, 0.0) / n)
            for i in ids
            if i in hold.boxes
        ]
        candidates.sort(key=lambda c: -c.score)
        return GestureResult(
            frame=self.index, hold_start=hold.start, hold_frames=frames, side=side,
            candidates=tuple(candidates), final=final,
        )
