"""When does a pointing gesture begin, hold and end -- read from the keypoint trajectory.

Nickel & Stiefelhagen split a pointing gesture into three phases: begin (the hand moves
towards the target), hold (the hand stays still at the pointing position -- the phase the
direction must be read in) and end (the hand moves away). They learn the phases with
HMMs; we have no training data, so a small state machine on two per-frame features does it:

- posture: does the arm/hand look like pointing? With hand keypoints: the index finger is
  stretched and the other fingers are curled; with body keypoints: the arm is raised away
  from the body (not hanging) and nearly straight. Both, when both are seen.
- speed: how fast the hand moves, in body sizes (shoulder widths) per second, measured
  between the means of the older and newer halves of a short window, which cancels most
  of the per-frame keypoint jitter.

IDLE --posture--> BEGIN --still for hold_s--> HOLD --moves or posture lost--> END
END behaves like BEGIN (the hand may settle on a second target); posture lost -> IDLE.
A hold shorter than `min_hold_s` is not a gesture.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from enum import Enum

from dialog_agent.perception.video.geometry import Point, angle_between
from dialog_agent.perception.video.keypoints import SIDES, Keypoints


class Phase(str, Enum):
    IDLE = "idle"
    BEGIN = "begin"
    HOLD = "hold"
    END = "end"


@dataclass(frozen=True)
class GestureConfig:
    fps: float = 30.0
    speed_window: int = 8  # frames; speed compares the means of its two halves
    hold_speed: float = 0.45  # body sizes / s: below this the hand is still
    move_speed: float = 0.9  # body sizes / s: above this a hold ends
    hold_s: float = 0.1  # still this long (after begin) -> hold
    move_s: float = 0.1  # moving this long -> the hold is over
    min_hold_s: float = 0.25  # shorter holds are not gestures
    lost_s: float = 0.12  # posture/person missing this long -> the gesture is over
    min_raise_deg: float = 20.0  # arm angle from hanging straight down
    min_straightness: float = 0.8  # |shoulder-wrist| / (upper arm + forearm)
    min_confidence: float = 0.3  # keypoints below this count as missing

    def frames(self, seconds: float) -> int:
        return max(1, int(round(seconds * self.fps)))


@dataclass(frozen=True)
class HandState:
    """The per-frame features of one arm."""

    side: str
    position: Point  # the point whose motion is tracked (the wrist: hand model, else body)
    scale: float  # pixels per body size (shoulder width, or a hand-size estimate)
    posture: bool  # looks like pointing
    raise_deg: float  # how far the arm is lifted (0 = hanging)


def _distance(a: Point, b: Point) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def _finger_pointing(kp: Keypoints, side: str, min_conf: float) -> bool | None:
    """Index stretched, middle/ring/pinky curled; None without hand keypoints."""
    get = lambda name: kp.get(f"{side}_hand_{name}", min_conf)  # noqa: E731
    wrist, mcp, pip, dip, tip = (get(n) for n in ("wrist", "index_mcp", "index_pip", "index_dip", "index_tip"))
    if None in (wrist, mcp, pip, dip, tip):
        return None
    bones = _distance(mcp, pip) + _distance(pip, dip) + _distance(dip, tip)
    palm = _distance(wrist, mcp)
    if bones <= 0 or palm <= 0:
        return None
    index_straight = _distance(mcp, tip) / bones > 0.85 and _distance(wrist, tip) > 1.5 * palm
    curled = 0
    for finger in ("middle", "ring", "pinky"):
        f_mcp, f_tip = get(f"{finger}_mcp"), get(f"{finger}_tip")
        if f_mcp is None or f_tip is None:
            continue
        if _distance(wrist, f_tip) < 1.25 * _distance(wrist, f_mcp):
            curled += 1
    return index_straight and curled >= 2


def hand_state(kp: Keypoints, side: str, config: GestureConfig) -> HandState | None:
    """The features of `side`'s arm, or None when neither its wrist nor its hand is seen."""
    c = config.min_confidence
    shoulder, elbow, wrist = kp.get(f"{side}_shoulder", c), kp.get(f"{side}_elbow", c), kp.get(f"{side}_wrist", c)
    other_shoulder = kp.get(f"{'right' if side == 'left' else 'left'}_shoulder", c)
    hand_wrist = kp.get(f"{side}_hand_wrist", c)
    position = hand_wrist or wrist  # both are the wrist: a hand dropout does not jump
    if position is None:
        return None

    scale = 0.0
    if shoulder is not None and other_shoulder is not None:
        scale = _distance(shoulder, other_shoulder)
    if scale <= 1.0 and hand_wrist is not None:
        middle_mcp = kp.get(f"{side}_hand_middle_mcp", c)
        if middle_mcp is not None:
            scale = 3.0 * _distance(hand_wrist, middle_mcp)  # shoulder width ~ 3 palm lengths
    scale = max(scale, 1.0)

    raise_deg = 0.0
    arm_pointing: bool | None = None
    if shoulder is not None and wrist is not None:
        raise_deg = angle_between((wrist[0] - shoulder[0], wrist[1] - shoulder[1]), (0.0, 1.0))
        raised = raise_deg >= config.min_raise_deg
        straight = True
        if elbow is not None:
            limb = _distance(shoulder, elbow) + _distance(elbow, wrist)
            straight = limb > 0 and _distance(shoulder, wrist) / limb >= config.min_straightness
        arm_pointing = raised and straight
    finger = _finger_pointing(kp, side, c)
    if finger is not None:
        posture = finger and arm_pointing is not False
    else:
        posture = bool(arm_pointing)
    return HandState(side=side, position=position, scale=scale, posture=posture, raise_deg=raise_deg)


@dataclass(frozen=True)
class PhaseStep:
    """What the segmenter says about one frame."""

    phase: Phase
    side: str | None
    hold_started: bool = False  # this frame opened a hold
    gesture_done: bool = False  # the hold that ran until the previous frame is a gesture
    hold_frames: int = 0  # length of the current (or just finished) hold


class GestureSegmenter:
    """Feed it one frame of keypoints at a time; it says the phase of each frame."""

    def __init__(self, config: GestureConfig | None = None) -> None:
        self.config = config or GestureConfig()
        self.reset()

    def reset(self) -> None:
        self.phase = Phase.IDLE
        self.side: str | None = None
        self._positions: deque[Point] = deque(maxlen=self.config.speed_window)
        self._still = 0
        self._moving = 0
        self._lost = 0
        self._hold = 0

    def _pick(self, kp: Keypoints) -> HandState | None:
        states = [s for s in (hand_state(kp, side, self.config) for side in SIDES) if s is not None]
        if not states:
            return None
        for state in states:  # stay with the arm already followed while it still points
            if state.side == self.side and state.posture:
                return state
        return max(states, key=lambda s: (s.posture, s.raise_deg))

    def speed(self, scale: float) -> float:
        """Body sizes per second between the older and newer half of the window."""
        n = len(self._positions)
        if n < 2:
            return math.inf
        half = n // 2
        old = list(self._positions)[:half]
        new = list(self._positions)[n - half:]
        ox, oy = sum(p[0] for p in old) / half, sum(p[1] for p in old) / half
        nx, ny = sum(p[0] for p in new) / half, sum(p[1] for p in new) / half
        frames_apart = n - half
        return math.hypot(nx - ox, ny - oy) / scale * self.config.fps / frames_apart

    def step(self, kp: Keypoints | None) -> PhaseStep:
        cfg = self.config
        state = self._pick(kp) if kp else None
        if state is not None and state.side != self.side:
            self._positions.clear()
            if self.phase is Phase.HOLD:  # the other arm took over: the hold is over
                return self._finish(state, lost=False)
            self.side = state.side
        if state is None or not state.posture:
            self._lost += 1
            if self._lost < cfg.frames(cfg.lost_s) and self.phase is not Phase.IDLE:
                if self.phase is Phase.HOLD:
                    self._hold += 1
                return PhaseStep(self.phase, self.side, hold_frames=self._hold)
            return self._finish(state, lost=True)
        self._lost = 0
        self._positions.append(state.position)
        speed = self.speed(state.scale)

        if self.phase in (Phase.IDLE, Phase.BEGIN, Phase.END):
            if self.phase is Phase.IDLE:
                self.phase = Phase.BEGIN
            self._still = self._still + 1 if speed < cfg.hold_speed else 0
            if self._still >= cfg.frames(cfg.hold_s):
                self.phase, self._hold = Phase.HOLD, 1
                return PhaseStep(Phase.HOLD, self.side, hold_started=True, hold_frames=1)
            return PhaseStep(self.phase, self.side)
        # HOLD
        self._moving = self._moving + 1 if speed > cfg.move_speed else 0
        if self._moving >= cfg.frames(cfg.move_s):
            return self._finish(state, lost=False)
        self._hold += 1
        return PhaseStep(Phase.HOLD, self.side, hold_frames=self._hold)

    def _finish(self, state: HandState | None, lost: bool) -> PhaseStep:
        """Leave the current phase: a hold becomes END (or IDLE when the arm is gone)."""
        was_hold, hold = self.phase is Phase.HOLD, self._hold
        done = was_hold and hold >= self.config.frames(self.config.min_hold_s)
        self._still, self._hold, self._moving = 0, 0, 0
        if lost:
            self.phase, self.side = Phase.IDLE, None
            self._positions.clear()
        else:
            self.phase = Phase.END
            self.side = state.side if state is not None else self.side
        return PhaseStep(self.phase, self.side, gesture_done=done, hold_frames=hold)

    def flush(self) -> PhaseStep:
        """The video ended: a hold still running counts if it was long enough."""
        step = self._finish(None, lost=True)
        return step
