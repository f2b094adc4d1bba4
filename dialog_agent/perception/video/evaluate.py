"""The Table 3 metrics of Constantin et al. (2022) for a pointing method on the synthetic benchmark.

For each pointing sample, O is the multiset of labels the method returns and g the true
target's label (Constantin et al., Sect. 5.1):
  exact   O = {g}          include  g in O and |O| > 1
  others  g not in O, |O| >= 1      none     O empty (also: no gesture recognised)
F1: the supplement that defines it is not in our copy of Constantin et al.; the Table 3 numbers
are reproduced (within rounding, to 0.5 points) by precision = (exact + include) /
(exact + include + others) -- of the answers given, how many contain the target -- and
recall = exact + include -- of all samples, how many found it. That is what we compute.
The false-positive rate is the share of non-pointing sequences in which a gesture was
recognised at all.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Iterable

from dialog_agent.perception.video.gesture import GestureConfig
from dialog_agent.perception.video.pipeline import GestureResult, PointingPipeline
from dialog_agent.perception.video.synthetic import FPS, HEIGHT, WIDTH, Sequence
from dialog_agent.perception.video.voting import ConsensusConfig


def outcome(labels: list[str], target: str) -> str:
    """exact / include / others / none for one sample."""
    if not labels:
        return "none"
    if target in labels:
        return "exact" if len(labels) == 1 else "include"
    return "others"


@dataclass(frozen=True)
class MethodScores:
    method: str
    margin: float
    samples: int
    exact: float
    include: float
    others: float
    none: float
    f1: float
    false_positive_rate: float
    non_pointing: int
    detector_frames: float  # share of frames the object detector ran on

    def to_dict(self) -> dict:
        return asdict(self)


def f1_score(exact: float, include: float, others: float) -> float:
    """F1 from the outcome shares (see the module docstring)."""
    hits = exact + include
    answered = hits + others
    if hits <= 0 or answered <= 0:
        return 0.0
    precision, recall = hits / answered, hits
    return 2 * precision * recall / (precision + recall)


def run_sequence(seq: Sequence, method: str, margin: float,
                 gesture: GestureConfig | None = None,
                 consensus: ConsensusConfig | None = None) -> tuple[list[GestureResult], int]:
    """The final gesture results the pipeline gives on one sequence, and detector calls."""
    pipe = PointingPipeline(WIDTH, HEIGHT, method=method, margin=margin,
                            gesture=gesture or GestureConfig(fps=FPS), consensus=consensus)
    results: list[GestureResult] = []
    for index, keypoints in enumerate(seq.frames):
        report = pipe.step(keypoints, lambda index=index: seq.detections[index])
        if report.result is not None and report.result.final:
            results.append(report.result)
    last = pipe.finish()
    if last is not None:
        results.append(last)
    return results, pipe.detector_calls


def answer_of(results: list[GestureResult]) -> list[str]:
    """One answer per sequence: the gesture with the longest hold."""
    if not results:
        return []
    return max(results, key=lambda r: r.hold_frames).labels


def evaluate(sequences: Iterable[Sequence], method: str, margin: float = 0.0,
             gesture: GestureConfig | None = None,
             consensus: ConsensusConfig | None = None) -> MethodScores:
    counts = {"exact": 0, "include": 0, "others": 0, "none": 0}
    pointing = false_positives = non_pointing = 0
    frames = detector_calls = 0
    for seq in sequences:
        results, calls = run_sequence(seq, method, margin, gesture, consensus)
        frames += len(seq.frames)
        detector_calls += calls
        if seq.pointing:
            pointing += 1
            counts[outcome(answer_of(results), seq.target_label or "")] += 1
        else:
            non_pointing += 1
            false_positives += bool(results)
    share = {k: v / pointing if pointing else 0.0 for k, v in counts.items()}
    return MethodScores(
        method=method, margin=margin, samples=pointing,
        exact=share["exact"], include=share["include"], others=share["others"], none=share["none"],
        f1=f1_score(share["exact"], share["include"], share["others"]),
        false_positive_rate=false_positives / non_pointing if non_pointing else 0.0,
        non_pointing=non_pointing,
        detector_frames=detector_calls / frames if frames else 0.0,
    )
