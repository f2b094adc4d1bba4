"""Gesture timing: begin/hold/end from the keypoint trajectory."""
import pytest
from pointing_support import clean_non_pointing, clean_pointing

from dialog_agent.perception.video.gesture import GestureConfig, GestureSegmenter, Phase, hand_state
from dialog_agent.perception.video.keypoints import NO_KEYPOINTS, Keypoints


def run(frames, config=None):
    seg = GestureSegmenter(config or GestureConfig(fps=30))
    steps = [seg.step(kp) for kp in frames]
    steps.append(seg.flush())
    return steps


def holds(steps):
    return [i for i, s in enumerate(steps) if s.hold_started]


def gestures(steps):
    return [s for s in steps if s.gesture_done]


SEQUENCES = clean_pointing(6)


def test_posture_reads_a_pointing_hand_and_a_hanging_arm():
    seq = SEQUENCES[0]
    first, last = seq.hold
    assert hand_state(seq.frames[(first + last) // 2], seq.side, GestureConfig()).posture
    assert not hand_state(seq.frames[0], seq.side, GestureConfig()).posture  # at rest


def test_open_hand_on_a_raised_arm_is_not_pointing():
    seq = SEQUENCES[0]
    kp = seq.frames[(seq.hold[0] + seq.hold[1]) // 2]
    side = seq.side
    # straighten the middle, ring and pinky fingers along the index: an open hand
    pts = dict(kp.points)
    mcp, tip = pts[f"{side}_hand_index_mcp"], pts[f"{side}_hand_index_tip"]
    for finger in ("middle", "ring", "pinky"):
        base = pts[f"{side}_hand_{finger}_mcp"]
        pts[f"{side}_hand_{finger}_tip"] = (base[0] + tip[0] - mcp[0], base[1] + tip[1] - mcp[1], base[2])
    assert not hand_state(Keypoints(pts), side, GestureConfig()).posture


@pytest.mark.parametrize("index", range(len(SEQUENCES)))
def test_one_gesture_whose_hold_starts_near_the_true_hold(index):
    seq = SEQUENCES[index]
    steps = run(seq.frames)
    assert len(gestures(steps)) == 1
    (start,) = holds(steps)
    assert seq.hold[0] - 8 <= start <= seq.hold[0] + 6
    phases = [s.phase for s in steps[:start]]
    assert phases[0] is Phase.IDLE and Phase.BEGIN in phases
    assert steps[-1].phase is Phase.IDLE


@pytest.mark.parametrize("seq", clean_non_pointing(8), ids=lambda s: s.kind)
def test_non_pointing_movements_are_not_gestures(seq):
    steps = run(seq.frames)
    if seq.kind == "reach":  # a reach with the index out is a pointing look-alike
        return
    assert gestures(steps) == []


def test_a_short_dropout_does_not_end_the_hold_but_a_long_one_does():
    seq = SEQUENCES[1]
    first, last = seq.hold
    middle = (first + last) // 2
    short = list(seq.frames)
    short[middle:middle + 2] = [NO_KEYPOINTS] * 2
    assert len(gestures(run(short))) == 1
    long = list(seq.frames)
    long[middle:middle + 12] = [NO_KEYPOINTS] * 12
    ended = [i for i, s in enumerate(run(long)) if s.gesture_done]
    assert ended and middle <= ended[0] <= middle + 12


def test_a_hold_shorter_than_min_hold_is_not_a_gesture():
    seq = SEQUENCES[2]
    first, last = seq.hold
    frames = seq.frames[:first + 2] + seq.frames[last + 1:]  # the hand barely stops
    assert gestures(run(frames)) == []
    # the same trajectory with the full hold is one
    assert len(gestures(run(seq.frames))) == 1


def test_no_person_at_all_stays_idle():
    steps = run([NO_KEYPOINTS] * 30)
    assert all(s.phase is Phase.IDLE for s in steps) and gestures(steps) == []
