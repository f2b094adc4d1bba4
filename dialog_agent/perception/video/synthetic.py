"""A procedural pointing benchmark: labelled boxes + body/hand keypoint trajectories.

Each scene is a 640x480 image with 3-7 tabletop objects (COCO labels) and a person who
faces the camera. A pointing sequence is rest -> begin -> hold -> end -> rest at 30 fps. The
person aims the way people do (the pointing-vector study: the eye-fingertip line goes
through the target, up to a small aiming error); the finger may deviate a little from that
line and the forearm more (Constantin et al.'s reason to prefer the finger: the arm often points
elsewhere than the index). The arm is solved as a two-link chain from the shoulder, so
forearm and shoulder->wrist lines come out of the same pose.

Hard cases, each drawn with a fixed probability: an object on the same line as the target
(behind it or in front of it), an object just beside the line (what margins catch), an
object with the target's label, keypoint jitter, frames with low keypoint confidence,
frames without hand keypoints, missed and jittered detections.

Non-pointing sequences: standing at rest, waving, reaching for an object (with an open
hand, sometimes with the index out, as when touching it), scratching the head with the
index finger, sweeping the stretched arm.

Everything comes from one `random.Random(seed)`, so the same seed gives the same
benchmark on every machine (DEFAULT_SEED is what `dialog-agent eval-pointing` uses).
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, field

from dialog_agent.perception.video.detectors import Detection
from dialog_agent.perception.video.geometry import Box, Point
from dialog_agent.perception.video.keypoints import HAND_POINTS, Keypoints

DEFAULT_SEED = 2022
WIDTH, HEIGHT, FPS = 640, 480, 30.0

TABLETOP_LABELS = (
    "cup", "bowl", "apple", "banana", "orange", "bottle", "wine glass", "fork", "knife",
    "spoon", "cell phone", "book", "scissors", "remote", "mouse", "sandwich", "vase",
    "teddy bear", "clock", "donut", "carrot", "broccoli", "toothbrush", "keyboard",
)  # fmt: skip
NON_POINTING_KINDS = ("rest", "wave", "reach", "scratch", "sweep")


@dataclass(frozen=True)
class NoiseConfig:
    body_sigma: float = 0.02  # pose keypoint jitter, in shoulder widths
    hand_sigma: float = 0.01  # hand keypoint jitter, in shoulder widths
    aim_sigma_deg: float = 3.0  # how exactly the person aims (eye-fingertip line)
    finger_sigma_deg: float = 5.0  # index direction vs the aiming line
    wrist_sigma_deg: float = 10.0  # palm direction vs the index
    low_confidence_p: float = 0.06  # per frame: keypoints unsure and noisier
    hand_dropout_p: float = 0.05  # per frame: no hand keypoints
    box_sigma: float = 1.5  # detection box jitter, pixels
    box_miss_p: float = 0.03  # per frame and object: not detected
    same_line_p: float = 0.35  # an object on the pointing line, behind or in front
    near_line_p: float = 0.35  # an object just beside the line
    same_label_p: float = 0.12  # a distractor with the target's label


@dataclass
class Sequence:
    """One benchmark sample: per-frame keypoints and detections plus the ground truth."""

    name: str
    kind: str  # "pointing" or a NON_POINTING_KINDS entry
    objects: list[Detection]  # the true boxes, with ids
    frames: list[Keypoints]
    detections: list[list[Detection]]  # what the detector sees per frame
    target_id: int | None = None
    hold: tuple[int, int] | None = None  # true hold phase, first and last frame
    side: str | None = None
    info: dict = field(default_factory=dict)

    @property
    def pointing(self) -> bool:
        return self.kind == "pointing"

    @property
    def target_label(self) -> str | None:
        for obj in self.objects:
            if obj.id == self.target_id:
                return obj.label
        return None


# ---------------------------------------------------------------- small vector helpers
def _add(a: Point, b: Point, k: float = 1.0) -> Point:
    return a[0] + k * b[0], a[1] + k * b[1]


def _sub(a: Point, b: Point) -> Point:
    return a[0] - b[0], a[1] - b[1]


def _norm(a: Point) -> float:
    return math.hypot(a[0], a[1])


def _unit(a: Point) -> Point:
    n = _norm(a) or 1.0
    return a[0] / n, a[1] / n


def _rot(a: Point, deg: float) -> Point:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return c * a[0] - s * a[1], s * a[0] + c * a[1]


def _lerp(a: Point, b: Point, t: float) -> Point:
    return a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t


def _smooth(t: float) -> float:
    t = max(0.0, min(1.0, t))
    return t * t * (3 - 2 * t)


# ---------------------------------------------------------------- the body model
@dataclass(frozen=True)
class Body:
    """A person facing the camera: their right side is on the image's left."""

    center_x: float
    shoulder_y: float
    sw: float  # shoulder width, pixels

    @property
    def upper_arm(self) -> float:
        return 0.75 * self.sw

    @property
    def forearm(self) -> float:
        return 0.65 * self.sw

    def outward(self, side: str) -> float:
        return -1.0 if side == "right" else 1.0  # image x direction away from the body

    def shoulder(self, side: str) -> Point:
        return self.center_x + self.outward(side) * self.sw / 2, self.shoulder_y

    def head(self) -> dict[str, Point]:
        nose = (self.center_x, self.shoulder_y - 0.55 * self.sw)
        return {
            "nose": nose,
            "right_eye": (nose[0] - 0.16 * self.sw, nose[1] - 0.1 * self.sw),
            "left_eye": (nose[0] + 0.16 * self.sw, nose[1] - 0.1 * self.sw),
        }

    def hips(self) -> dict[str, Point]:
        y = self.shoulder_y + 1.45 * self.sw
        return {"right_hip": (self.center_x - 0.3 * self.sw, y), "left_hip": (self.center_x + 0.3 * self.sw, y)}

    def elbow_for(self, side: str, wrist: Point, down: bool = True) -> Point:
        """Two-link inverse kinematics: the elbow below (or above) the shoulder-wrist line."""
        s = self.shoulder(side)
        a, b = self.upper_arm, self.forearm
        d = min(_norm(_sub(wrist, s)), (a + b) * 0.999)
        d = max(d, abs(a - b) + 1e-3)
        u = _unit(_sub(wrist, s))
        along = (a * a - b * b + d * d) / (2 * d)
        across = math.sqrt(max(a * a - along * along, 0.0))
        n1, n2 = (-u[1], u[0]), (u[1], -u[0])
        n = n1 if (n1[1] > n2[1]) == down else n2  # elbows mostly bend downwards
        return _add(_add(s, u, along), n, across)


def hand_points(wrist: Point, palm_dir: Point, index_dir: Point, sw: float, shape: str, side: str) -> dict[str, Point]:
    """21 hand landmarks. shape: 'point' (index out, others curled), 'open' (all fingers
    out), 'relaxed' (fingers loosely out along the palm)."""
    d = _unit(palm_dir)
    # the thumb side: for a right hand seen from the front with fingers up, thumb is image-left
    n = (-d[1], d[0]) if side == "right" else (d[1], -d[0])
    pts: dict[str, Point] = {"wrist": wrist}
    bases = {"index": 0.05, "middle": 0.0, "ring": -0.045, "pinky": -0.085}
    lengths = {"index": (0.11, 0.065, 0.055), "middle": (0.12, 0.07, 0.06),
               "ring": (0.11, 0.065, 0.055), "pinky": (0.09, 0.05, 0.045)}  # fmt: skip
    for finger, offset in bases.items():
        mcp = _add(_add(wrist, d, 0.22 * sw * (0.92 if finger == "pinky" else 1.0)), n, offset * sw)
        l1, l2, l3 = (length * sw for length in lengths[finger])
        out = shape in ("open", "relaxed") or (shape == "point" and finger == "index")
        if out:
            fdir = _unit(index_dir) if finger == "index" and shape == "point" else d
            if shape == "relaxed":
                fdir = _rot(d, 12.0 if side == "right" else -12.0)
            pip = _add(mcp, fdir, l1)
            dip = _add(pip, fdir, l2)
            tip = _add(dip, fdir, l3)
        else:  # curled: the finger folds back onto the palm
            pip = _add(mcp, d, 0.5 * l1)
            dip = _add(pip, d, -0.35 * l2)
            tip = _add(mcp, d, -0.25 * l1)
        pts.update({f"{finger}_mcp": mcp, f"{finger}_pip": pip, f"{finger}_dip": dip, f"{finger}_tip": tip})
    thumb_dir = _unit(_add(d, n, 0.9))
    cmc = _add(_add(wrist, d, 0.05 * sw), n, 0.04 * sw)
    tmcp = _add(cmc, thumb_dir, 0.08 * sw)
    tip_dir = thumb_dir if shape == "open" else _unit(_add(d, n, -0.3))
    tip_ip = _add(tmcp, tip_dir, 0.05 * sw)
    pts.update({"thumb_cmc": cmc, "thumb_mcp": tmcp, "thumb_ip": tip_ip, "thumb_tip": _add(tip_ip, tip_dir, 0.04 * sw)})
    return pts


@dataclass(frozen=True)
class Pose:
    """The true (noise-free) pose of one frame: the moving arm plus the hand shape."""

    side: str
    wrist: Point
    palm_dir: Point
    index_dir: Point
    shape: str
    elbow_down: bool = True


def _rest_pose(body: Body, side: str, rng: random.Random) -> Pose:
    s = body.shoulder(side)
    out = body.outward(side)
    reach = 0.95 * (body.upper_arm + body.forearm)
    direction = _rot((0.0, 1.0), -out * rng.uniform(3, 10))
    wrist = _add(s, direction, reach)
    return Pose(side, wrist, direction, direction, "relaxed")


def _interp(a: Pose, b: Pose, t: float) -> Pose:
    t = _smooth(t)
    shape = b.shape if t >= 0.5 else a.shape
    return Pose(
        a.side, _lerp(a.wrist, b.wrist, t), _unit(_lerp(a.palm_dir, b.palm_dir, t)),
        _unit(_lerp(a.index_dir, b.index_dir, t)), shape, b.elbow_down if t >= 0.5 else a.elbow_down,
    )


# ---------------------------------------------------------------- scene layout
def _overlaps(box: Box, others: list[Box], gap: float) -> bool:
    return any(
        box[0] < o[2] + gap and o[0] < box[2] + gap and box[1] < o[3] + gap and o[1] < box[3] + gap
        for o in others
    )


def _random_box(rng: random.Random, region: Box) -> Box:
    w, h = rng.uniform(28, 80), rng.uniform(28, 80)
    x = rng.uniform(region[0], max(region[0], region[2] - w))
    y = rng.uniform(region[1], max(region[1], region[3] - h))
    return (x, y, x + w, y + h)


def _box_at(center: Point, rng: random.Random) -> Box:
    w, h = rng.uniform(28, 70), rng.uniform(28, 70)
    return (center[0] - w / 2, center[1] - h / 2, center[0] + w / 2, center[1] + h / 2)


def _inside(box: Box, margin: float = 4.0) -> bool:
    return box[0] >= margin and box[1] >= margin and box[2] <= WIDTH - margin and box[3] <= HEIGHT - margin


def _make_body(rng: random.Random) -> Body:
    on_left = rng.random() < 0.5
    sw = rng.uniform(75, 105)
    cx = rng.uniform(95, 150) if on_left else rng.uniform(WIDTH - 150, WIDTH - 95)
    return Body(center_x=cx, shoulder_y=rng.uniform(150, 190), sw=sw)


def _object_region(body: Body) -> Box:
    """Where objects stand: the half of the image the person does not occupy."""
    if body.center_x < WIDTH / 2:
        return (body.center_x + 1.3 * body.sw, 40.0, WIDTH - 10.0, HEIGHT - 10.0)
    return (10.0, 40.0, body.center_x - 1.3 * body.sw, HEIGHT - 10.0)


def _layout(rng: random.Random, body: Body, count: int) -> list[Box]:
    region = _object_region(body)
    boxes: list[Box] = []
    for _ in range(count * 40):
        if len(boxes) == count:
            break
        box = _random_box(rng, region)
        if _inside(box) and not _overlaps(box, boxes, 12.0):
            boxes.append(box)
    return boxes


# ---------------------------------------------------------------- the pointing pose
def _aim_pose(body: Body, side: str, target: Point, rng: random.Random, noise: NoiseConfig) -> tuple[Pose, Point]:
    """The hold pose and the point the aiming line starts from.

    Two aiming styles, half of the people each: "eye" -- the eye-fingertip line goes
    through the target (how people point when they see the target); "arm" -- the
    shoulder-fingertip line does (the whole arm aims, as in casual or blind pointing).
    Either way the aim is off by a small error, the index deviates a little from the aim
    and the elbow is bent a little (mostly downwards), which is what the forearm line sees."""
    style = "eye" if rng.random() < 0.5 else "arm"
    eye = body.head()[f"{side}_eye"] if style == "eye" else body.shoulder(side)
    aim = _unit(_rot(_sub(target, eye), rng.gauss(0.0, noise.aim_sigma_deg)))
    index_dir = _rot(aim, rng.gauss(0.0, noise.finger_sigma_deg))
    palm_dir = _rot(index_dir, rng.gauss(0.0, noise.wrist_sigma_deg))
    sw = body.sw
    # fingertip = wrist + h (h fixed by the hand shape), fingertip = eye + s * aim
    shape = hand_points((0.0, 0.0), palm_dir, index_dir, sw, "point", side)
    h = shape["index_tip"]
    shoulder = body.shoulder(side)
    reach = rng.uniform(0.95, 0.995) * (body.upper_arm + body.forearm)  # nearly straight
    # |eye - h - shoulder + s * aim| = reach  -> quadratic in s
    c = _sub(_sub(eye, h), shoulder)
    bq = 2 * (c[0] * aim[0] + c[1] * aim[1])
    cq = c[0] ** 2 + c[1] ** 2 - reach**2
    disc = bq * bq - 4 * cq
    s = (-bq + math.sqrt(disc)) / 2 if disc >= 0 else reach
    tip = _add(eye, aim, s)
    wrist = _sub(tip, h)
    return Pose(side, wrist, palm_dir, index_dir, "point", elbow_down=rng.random() < 0.7), eye


# ---------------------------------------------------------------- keypoints with noise
def _frame_keypoints(body: Body, pose: Pose, other: Pose, rng: random.Random, noise: NoiseConfig) -> Keypoints:
    sw = body.sw
    low = rng.random() < noise.low_confidence_p
    conf_body = rng.uniform(0.15, 0.45) if low else rng.uniform(0.75, 1.0)
    conf_hand = rng.uniform(0.2, 0.45) if low else rng.uniform(0.8, 1.0)
    k = 5.0 if low else 1.0
    points: dict[str, tuple[float, float, float]] = {}

    def put(name: str, p: Point, sigma: float, conf: float) -> None:
        points[name] = (p[0] + rng.gauss(0, sigma * sw * k), p[1] + rng.gauss(0, sigma * sw * k), conf)

    for name, p in {**body.head(), **body.hips()}.items():
        put(name, p, noise.body_sigma, conf_body)
    for arm in (pose, other):
        put(f"{arm.side}_shoulder", body.shoulder(arm.side), noise.body_sigma, conf_body)
        put(f"{arm.side}_elbow", body.elbow_for(arm.side, arm.wrist, arm.elbow_down), noise.body_sigma, conf_body)
        put(f"{arm.side}_wrist", arm.wrist, noise.body_sigma, conf_body)
        if rng.random() < noise.hand_dropout_p:
            continue
        hand = hand_points(arm.wrist, arm.palm_dir, arm.index_dir, sw, arm.shape, arm.side)
        for name in HAND_POINTS:
            put(f"{arm.side}_hand_{name}", hand[name], noise.hand_sigma, conf_hand)
    return Keypoints(points)


def _frame_detections(objects: list[Detection], rng: random.Random, noise: NoiseConfig) -> list[Detection]:
    seen = []
    for obj in objects:
        if rng.random() < noise.box_miss_p:
            continue
        j = [rng.gauss(0, noise.box_sigma) for _ in range(4)]
        x1, y1, x2, y2 = obj.bbox
        box = (x1 + j[0], y1 + j[1], max(x1 + j[0], x2 + j[2]), max(y1 + j[1], y2 + j[3]))
        seen.append(Detection(obj.label, box, round(rng.uniform(0.5, 0.99), 3), obj.id))
    return seen


def _durations(rng: random.Random) -> tuple[int, ...]:
    f = lambda lo, hi: int(round(rng.uniform(lo, hi) * FPS))  # noqa: E731
    return f(0.3, 0.9), f(0.4, 0.8), f(0.4, 1.5), f(0.4, 0.8), f(0.3, 0.8)


def _pointing(index: int, rng: random.Random, noise: NoiseConfig) -> Sequence:
    for _ in range(50):  # a few layouts may not fit; draw again
        body = _make_body(rng)
        boxes = _layout(rng, body, rng.randint(4, 8))
        if len(boxes) < 3:
            continue
        target_box = rng.choice(boxes)
        side = "left" if (target_box[0] + target_box[2]) / 2 > body.center_x else "right"
        tc = ((target_box[0] + target_box[2]) / 2, (target_box[1] + target_box[3]) / 2)
        hold_pose, eye = _aim_pose(body, side, tc, rng, noise)
        others = [b for b in boxes if b != target_box]
        line_dir = _unit(_sub(tc, eye))
        extra: list[str] = []
        if rng.random() < noise.same_line_p:  # behind or in front of the target, on the line
            along = rng.choice((-1.0, 1.0)) * rng.uniform(70, 150)
            cand = _box_at(_add(tc, line_dir, along), rng)
            if _inside(cand) and not _overlaps(cand, [target_box], 6.0) and _norm(_sub(_add(tc, line_dir, along), hold_pose.wrist)) > 60:
                others = [b for b in others if not _overlaps(b, [cand], 6.0)]
                others.append(cand)
                extra.append("same_line")
        if rng.random() < noise.near_line_p:
            normal = (-line_dir[1], line_dir[0])
            along = rng.uniform(-60, 60)
            center = _add(_add(tc, line_dir, along), normal, rng.choice((-1, 1)) * rng.uniform(45, 75))
            cand = _box_at(center, rng)
            if _inside(cand) and not _overlaps(cand, [target_box], 4.0):
                others = [b for b in others if not _overlaps(b, [cand], 4.0)]
                others.append(cand)
                extra.append("near_line")
        labels = rng.sample(TABLETOP_LABELS, len(others) + 1)
        target_label = labels[0]
        if others and rng.random() < noise.same_label_p:
            labels[1] = target_label
            extra.append("same_label")
        objects = [Detection(target_label, target_box, 1.0, 1)]
        objects += [Detection(lab, box, 1.0, i + 2) for i, (lab, box) in enumerate(zip(labels[1:], others))]
        rng.shuffle(objects)
        break
    else:  # pragma: no cover - the layout loop always succeeds in practice
        raise RuntimeError("could not lay out a pointing scene")

    other_side = "right" if side == "left" else "left"
    rest = _rest_pose(body, side, rng)
    other = _rest_pose(body, other_side, rng)
    r1, begin, hold, end, r2 = _durations(rng)
    poses: list[Pose] = [rest] * r1
    poses += [_interp(rest, hold_pose, (i + 1) / begin) for i in range(begin)]
    tremor = [rng.uniform(0, 2 * math.pi) for _ in range(2)]
    for i in range(hold):
        wobble = (0.006 * body.sw * math.sin(tremor[0] + i * 0.5), 0.006 * body.sw * math.sin(tremor[1] + i * 0.37))
        poses.append(Pose(side, _add(hold_pose.wrist, wobble), hold_pose.palm_dir, hold_pose.index_dir, "point", hold_pose.elbow_down))
    poses += [_interp(hold_pose, rest, (i + 1) / end) for i in range(end)]
    poses += [rest] * r2
    frames = [_frame_keypoints(body, p, other, rng, noise) for p in poses]
    detections = [_frame_detections(objects, rng, noise) for _ in poses]
    return Sequence(
        name=f"point-{index:04d}", kind="pointing", objects=objects, frames=frames,
        detections=detections, target_id=1, hold=(r1 + begin, r1 + begin + hold - 1), side=side,
        info={"cases": extra},
    )


def _non_pointing(index: int, kind: str, rng: random.Random, noise: NoiseConfig) -> Sequence:
    body = _make_body(rng)
    boxes = _layout(rng, body, rng.randint(3, 7))
    labels = rng.sample(TABLETOP_LABELS, len(boxes))
    objects = [Detection(lab, box, 1.0, i + 1) for i, (lab, box) in enumerate(zip(labels, boxes))]
    side = rng.choice(("left", "right"))
    other_side = "right" if side == "left" else "left"
    rest = _rest_pose(body, side, rng)
    other = _rest_pose(body, other_side, rng)
    s = body.shoulder(side)
    out = body.outward(side)
    arm = body.upper_arm + body.forearm
    n = int(rng.uniform(2.0, 3.5) * FPS)
    poses: list[Pose] = []
    if kind == "rest":
        for i in range(n):
            sway = 0.03 * body.sw * math.sin(i / 9.0)
            poses.append(Pose(side, _add(rest.wrist, (sway, 0.0)), rest.palm_dir, rest.index_dir, "relaxed"))
    elif kind == "wave":
        up = _rot((0.0, -1.0), out * 25)
        wrist = _add(s, up, 0.8 * arm)
        lead = [_interp(rest, Pose(side, wrist, up, up, "open"), (i + 1) / 15) for i in range(15)]
        poses = [rest] * 10 + lead
        for i in range(n):
            angle = 35 * math.sin(i * 2 * math.pi / 12)
            d = _rot(up, out * 20 + angle)
            poses.append(Pose(side, _add(s, d, 0.8 * arm), d, d, "open"))
        poses += [_interp(poses[-1], rest, (i + 1) / 15) for i in range(15)] + [rest] * 10
    elif kind in ("reach", "sweep"):
        target = rng.choice(boxes)
        tc = ((target[0] + target[2]) / 2, (target[1] + target[3]) / 2)
        aim = _unit(_sub(tc, s))
        # a reach is done with an open hand, but now and then with the index out (touching
        # a button looks just like pointing: an honest source of false positives)
        shape = "point" if kind == "sweep" or rng.random() < 0.3 else "open"
        hold_pose = Pose(side, _add(s, aim, 0.93 * arm), aim, aim, shape)
        poses = [rest] * 10 + [_interp(rest, hold_pose, (i + 1) / 18) for i in range(18)]
        if kind == "reach":  # grasp: the hand stays on the object for a moment
            poses += [hold_pose] * int(rng.uniform(0.3, 0.8) * FPS)
        else:  # sweep the stretched arm across the table, never resting
            for i in range(n):
                d = _rot(aim, 30 * math.sin(i * 2 * math.pi / 40))
                poses.append(Pose(side, _add(s, d, 0.93 * arm), d, d, "point"))
        poses += [_interp(poses[-1], rest, (i + 1) / 18) for i in range(18)] + [rest] * 10
    elif kind == "scratch":
        head = body.head()[f"{side}_eye"]
        wrist = _add(head, (out * 0.25 * body.sw, 0.35 * body.sw))
        d = _unit(_sub(head, wrist))
        hold_pose = Pose(side, wrist, d, d, "point")
        poses = [rest] * 10 + [_interp(rest, hold_pose, (i + 1) / 18) for i in range(18)]
        for i in range(int(rng.uniform(0.6, 1.5) * FPS)):
            jiggle = (0.0, 0.04 * body.sw * math.sin(i * 1.7))
            poses.append(Pose(side, _add(wrist, jiggle), d, d, "point"))
        poses += [_interp(poses[-1], rest, (i + 1) / 18) for i in range(18)] + [rest] * 10
    else:
        raise ValueError(f"unknown non-pointing kind {kind!r}")
    frames = [_frame_keypoints(body, p, other, rng, noise) for p in poses]
    detections = [_frame_detections(objects, rng, noise) for _ in poses]
    return Sequence(
        name=f"{kind}-{index:04d}", kind=kind, objects=objects, frames=frames,
        detections=detections, side=side,
    )


def generate(n: int = 200, seed: int = DEFAULT_SEED, non_pointing: int | None = None,
             noise: NoiseConfig | None = None) -> list[Sequence]:
    """`n` pointing sequences and `non_pointing` (default n // 4) non-pointing ones."""
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    noise = noise or NoiseConfig()
    rng = random.Random(seed)
    sequences = [_pointing(i, rng, noise) for i in range(n)]
    count = n // 4 if non_pointing is None else non_pointing
    for i in range(count):
        sequences.append(_non_pointing(i, NON_POINTING_KINDS[i % len(NON_POINTING_KINDS)], rng, noise))
    return sequences
