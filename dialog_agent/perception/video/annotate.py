"""Draw what the pipeline saw onto a frame: keypoints, the pointing line, boxes, candidates.

Colours (BGR): body keypoints blue, hand keypoints cyan, the line from the hand to the
image border yellow, detected boxes grey, boxes the line meets this frame orange, the
candidates of the last recognised gesture green with their scores.
"""
from __future__ import annotations

from typing import Any, Sequence

from dialog_agent.perception.video.keypoints import Keypoints
from dialog_agent.perception.video.pipeline import Candidate, FrameReport

BODY, HAND, LINE = (255, 128, 0), (255, 255, 0), (0, 255, 255)
BOX, HIT, CHOSEN, TEXT = (160, 160, 160), (0, 140, 255), (0, 200, 0), (255, 255, 255)


def _pt(p) -> tuple[int, int]:
    return int(round(p[0])), int(round(p[1]))


def annotate(bgr: Any, keypoints: Keypoints, report: FrameReport,
             chosen: Sequence[Candidate] = ()) -> Any:
    """A copy of `bgr` with the drawing on it."""
    import cv2

    out = bgr.copy()
    for name, (x, y, conf) in keypoints.points.items():
        colour = HAND if "_hand_" in name else BODY
        cv2.circle(out, _pt((x, y)), 2 if "_hand_" in name else 4, colour, -1)
    for det in report.detections:
        colour = HIT if det.id in report.hits else BOX
        x1, y1, x2, y2 = det.bbox
        cv2.rectangle(out, _pt((x1, y1)), _pt((x2, y2)), colour, 2)
        cv2.putText(out, det.label, _pt((x1, y1 - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1)
    if report.line is not None:
        cv2.line(out, _pt(report.line.base), _pt(report.line.tip), LINE, 2)
    if report.segment is not None:
        cv2.line(out, _pt(report.segment[0]), _pt(report.segment[1]), LINE, 1)
    for cand in chosen:
        x1, y1, x2, y2 = cand.bbox
        cv2.rectangle(out, _pt((x1, y1)), _pt((x2, y2)), CHOSEN, 3)
        cv2.putText(out, f"{cand.label} {cand.score:.2f}", _pt((x1, y2 + 14)),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.45, CHOSEN, 1)
    status = f"frame {report.index}  {report.phase.value}" + (f"  ({report.side} arm)" if report.side else "")
    cv2.putText(out, status, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.55, TEXT, 1)
    return out
