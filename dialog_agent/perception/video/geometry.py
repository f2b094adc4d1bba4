"""2-D geometry of a pointing line in image pixels: rays, the image border, boxes.

Constantin et al. (2022, Sect. 3.1) draw a line through two body/hand points, extends it "till the end
of the image" and takes the object boxes it overlaps; "+" methods add a margin around the
line. Everything here is plain floats on purpose: a frame has a handful of boxes, and
per-call numpy overhead would cost more than the arithmetic (the timing target is
>= 5,000 frames/s on one core). Coordinates: x to the right, y down, boxes (x1, y1, x2, y2)
with x1 <= x2, y1 <= y2.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

Point = tuple[float, float]
Box = tuple[float, float, float, float]

_EPS = 1e-9


@dataclass(frozen=True)
class Ray:
    """A half-line: starts at `origin` (the hand) and runs along the unit vector `direction`."""

    origin: Point
    direction: Point

    def at(self, t: float) -> Point:
        return (self.origin[0] + t * self.direction[0], self.origin[1] + t * self.direction[1])


def ray_through(base: Point, tip: Point, min_length: float = 1e-6) -> Ray | None:
    """The ray that starts at `tip` and points away from `base` (elbow->wrist, eye->wrist,
    knuckle->fingertip). None when the two points (nearly) coincide: no direction."""
    dx, dy = tip[0] - base[0], tip[1] - base[1]
    length = math.hypot(dx, dy)
    if not length > min_length:  # also catches NaN
        return None
    return Ray(origin=(float(tip[0]), float(tip[1])), direction=(dx / length, dy / length))


def clip_ray(ray: Ray, box: Box) -> tuple[float, float] | None:
    """Parameter interval [t0, t1] (t >= 0) where the ray lies inside `box`, or None.

    Liang-Barsky clipping; a ray that only touches an edge counts as inside (t0 == t1)."""
    t0, t1 = 0.0, math.inf
    for p, lo, hi, d in (
        (ray.origin[0], box[0], box[2], ray.direction[0]),
        (ray.origin[1], box[1], box[3], ray.direction[1]),
    ):
        if abs(d) < _EPS:
            if p < lo or p > hi:
                return None
            continue
        a, b = (lo - p) / d, (hi - p) / d
        if a > b:
            a, b = b, a
        t0, t1 = max(t0, a), min(t1, b)
        if t0 > t1:
            return None
    return t0, t1


def cast_to_border(ray: Ray, width: float, height: float) -> tuple[Point, Point] | None:
    """The part of the ray inside the image [0, width] x [0, height], as (start, end): start
    is the hand (or where the ray enters the image), end is where it leaves through the
    border. None when the ray never crosses the image."""
    span = clip_ray(ray, (0.0, 0.0, float(width), float(height)))
    if span is None or math.isinf(span[1]):
        return None
    return ray.at(span[0]), ray.at(span[1])


def segment_hits_box(start: Point, end: Point, box: Box) -> bool:
    """Whether the closed segment start-end intersects the closed box."""
    return segment_box_distance(start, end, box) == 0.0


def point_box_distance(point: Point, box: Box) -> float:
    """Euclidean distance from a point to a box (0 inside or on the edge)."""
    dx = max(box[0] - point[0], 0.0, point[0] - box[2])
    dy = max(box[1] - point[1], 0.0, point[1] - box[3])
    return math.hypot(dx, dy)


def point_segment_distance(point: Point, start: Point, end: Point) -> float:
    """Euclidean distance from a point to the closed segment start-end."""
    vx, vy = end[0] - start[0], end[1] - start[1]
    wx, wy = point[0] - start[0], point[1] - start[1]
    length2 = vx * vx + vy * vy
    t = 0.0 if length2 < _EPS else max(0.0, min(1.0, (wx * vx + wy * vy) / length2))
    return math.hypot(wx - t * vx, wy - t * vy)


def point_ray_distance(point: Point, ray: Ray) -> float:
    """Euclidean distance from a point to the half-line (points behind the hand measure to
    the hand itself)."""
    wx, wy = point[0] - ray.origin[0], point[1] - ray.origin[1]
    t = max(0.0, wx * ray.direction[0] + wy * ray.direction[1])
    return math.hypot(wx - t * ray.direction[0], wy - t * ray.direction[1])


def _corners(box: Box) -> tuple[Point, Point, Point, Point]:
    return (box[0], box[1]), (box[2], box[1]), (box[2], box[3]), (box[0], box[3])


def segment_box_distance(start: Point, end: Point, box: Box) -> float:
    """Euclidean distance between the segment and the box, 0 when they intersect.

    For two disjoint convex shapes the closest pair has a vertex of one of them, so the
    distance is the least of: the segment's endpoints to the box, the box corners to the
    segment. Exact, no sampling."""
    dx, dy = end[0] - start[0], end[1] - start[1]
    length = math.hypot(dx, dy)
    if length > _EPS:
        span = clip_ray(Ray(start, (dx / length, dy / length)), box)
        if span is not None and span[0] <= length:
            return 0.0
    elif point_box_distance(start, box) == 0.0:
        return 0.0
    return min(
        point_box_distance(start, box),
        point_box_distance(end, box),
        *(point_segment_distance(corner, start, end) for corner in _corners(box)),
    )


def segment_near_box(start: Point, end: Point, box: Box, margin: float = 0.0) -> bool:
    """The overlap test of Constantin et al.: the segment crosses the box, or (margin > 0) passes
    within `margin` pixels of it -- a line drawn `2 * margin` pixels thick, round caps."""
    return segment_box_distance(start, end, box) <= max(margin, 0.0)


def ray_box_distance(ray: Ray, box: Box) -> float:
    """Euclidean distance from the half-line to the box, 0 when the ray crosses it."""
    if clip_ray(ray, box) is not None:
        return 0.0
    return min(
        point_box_distance(ray.origin, box),
        *(point_ray_distance(corner, ray) for corner in _corners(box)),
    )


def box_center(box: Box) -> Point:
    return ((box[0] + box[2]) / 2.0, (box[1] + box[3]) / 2.0)


def angle_between(a: Point, b: Point) -> float:
    """Unsigned angle in degrees between two vectors (0 when either is zero)."""
    na, nb = math.hypot(*a), math.hypot(*b)
    if na < _EPS or nb < _EPS:
        return 0.0
    cos = (a[0] * b[0] + a[1] * b[1]) / (na * nb)
    return math.degrees(math.acos(max(-1.0, min(1.0, cos))))
