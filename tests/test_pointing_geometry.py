"""Pointing-line geometry: rays, casting to the image border, box hits, margins, distances."""
import math

import pytest

from dialog_agent.perception.video.geometry import (
    Ray,
    cast_to_border,
    clip_ray,
    point_ray_distance,
    ray_box_distance,
    ray_through,
    segment_box_distance,
    segment_hits_box,
    segment_near_box,
)
from dialog_agent.perception.video.scoring import inverse_distance_scores


def close(a, b, tol=1e-9):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def test_ray_starts_at_the_hand_and_points_away_from_the_base():
    ray = ray_through((100.0, 200.0), (103.0, 196.0))  # elbow -> wrist
    assert ray.origin == (103.0, 196.0)
    assert close(ray.direction, (0.6, -0.8))


def test_ray_needs_two_distinct_points():
    assert ray_through((5.0, 5.0), (5.0, 5.0)) is None
    assert ray_through((5.0, 5.0), (float("nan"), 5.0)) is None


@pytest.mark.parametrize(
    "origin, direction, end",
    [
        ((100.0, 100.0), (1.0, 0.0), (640.0, 100.0)),  # right border
        ((100.0, 100.0), (-1.0, 0.0), (0.0, 100.0)),  # left border
        ((100.0, 100.0), (0.0, 1.0), (100.0, 480.0)),  # bottom
        ((100.0, 100.0), (0.0, -1.0), (100.0, 0.0)),  # top
        ((320.0, 240.0), (1 / math.sqrt(2), 1 / math.sqrt(2)), (560.0, 480.0)),  # diagonal, bottom first
        ((600.0, 50.0), (0.8, -0.6), (640.0, 20.0)),
    ],
)
def test_cast_to_border_ends_where_the_ray_leaves_the_image(origin, direction, end):
    start, stop = cast_to_border(Ray(origin, direction), 640, 480)
    assert close(start, origin)
    assert close(stop, end, 1e-6)


def test_cast_from_outside_the_image_starts_where_the_ray_enters():
    start, stop = cast_to_border(Ray((-100.0, 240.0), (1.0, 0.0)), 640, 480)
    assert close(start, (0.0, 240.0)) and close(stop, (640.0, 240.0))


def test_cast_that_never_meets_the_image_gives_none():
    assert cast_to_border(Ray((-100.0, 240.0), (-1.0, 0.0)), 640, 480) is None
    assert cast_to_border(Ray((-10.0, -10.0), (0.0, -1.0)), 640, 480) is None


def test_segment_crossing_touching_and_missing_a_box():
    box = (10.0, 10.0, 20.0, 20.0)
    assert segment_hits_box((0.0, 15.0), (30.0, 15.0), box)  # straight through
    assert segment_hits_box((0.0, 0.0), (30.0, 30.0), box)  # diagonal through corners
    assert segment_hits_box((0.0, 10.0), (30.0, 10.0), box)  # along the top edge
    assert segment_hits_box((15.0, 15.0), (16.0, 16.0), box)  # wholly inside
    assert not segment_hits_box((0.0, 25.0), (30.0, 25.0), box)  # passes below
    assert not segment_hits_box((0.0, 15.0), (9.0, 15.0), box)  # stops short
    assert not segment_hits_box((0.0, 19.9), (19.9, 0.0), box)  # x + y = 19.9 just misses (10, 10)
    assert segment_box_distance((0.0, 19.9), (19.9, 0.0), box) == pytest.approx(0.1 / math.sqrt(2))
    assert segment_hits_box((0.0, 40.0), (40.0, 0.0), box)  # x + y = 40 touches corner (20, 20)


def test_margin_is_the_exact_distance_from_the_line():
    box = (10.0, 10.0, 20.0, 20.0)
    start, end = (0.0, 30.0), (30.0, 30.0)  # 10 px below the box
    assert segment_box_distance(start, end, box) == pytest.approx(10.0)
    assert not segment_near_box(start, end, box, margin=9.99)
    assert segment_near_box(start, end, box, margin=10.0)
    # past the end of the segment the margin is round: distance to the corner (3, 4) -> 5
    assert segment_box_distance((0.0, 0.0), (7.0, 0.0), (10.0, 4.0, 12.0, 6.0)) == pytest.approx(5.0)
    assert not segment_near_box((0.0, 0.0), (7.0, 0.0), (10.0, 4.0, 12.0, 6.0), margin=4.9)
    assert segment_near_box((0.0, 0.0), (7.0, 0.0), (10.0, 4.0, 12.0, 6.0), margin=5.0)
    assert not segment_near_box(start, end, box, margin=-5.0)  # negative margin = none


def test_clip_ray_interval():
    t0, t1 = clip_ray(Ray((0.0, 15.0), (1.0, 0.0)), (10.0, 10.0, 20.0, 20.0))
    assert (t0, t1) == (10.0, 20.0)
    assert clip_ray(Ray((30.0, 15.0), (1.0, 0.0)), (10.0, 10.0, 20.0, 20.0)) is None  # behind


def test_distance_from_a_ray_counts_only_the_half_line():
    ray = Ray((0.0, 0.0), (1.0, 0.0))
    assert point_ray_distance((5.0, 3.0), ray) == pytest.approx(3.0)
    assert point_ray_distance((-4.0, 3.0), ray) == pytest.approx(5.0)  # behind the hand
    assert ray_box_distance(ray, (10.0, -1.0, 12.0, 1.0)) == 0.0  # crossed
    assert ray_box_distance(ray, (10.0, 2.0, 12.0, 4.0)) == pytest.approx(2.0)
    assert ray_box_distance(ray, (-6.0, 3.0, -4.0, 5.0)) == pytest.approx(5.0)  # behind: to the origin


def test_inverse_distance_scores_prefer_the_box_on_the_ray():
    ray = Ray((0.0, 0.0), (1.0, 0.0))
    on_line = (90.0, -10.0, 110.0, 10.0)
    beside = (90.0, 30.0, 110.0, 50.0)
    mirror = (90.0, -50.0, 110.0, -30.0)
    scores = inverse_distance_scores(ray, [on_line, beside, mirror], eps=5.0)
    assert sum(scores) == pytest.approx(1.0)
    assert scores[0] > scores[1]
    assert scores[1] == pytest.approx(scores[2])  # same distance, same score
    # weights 1/(0+5), 1/(40+5), 1/(40+5)
    assert scores[0] == pytest.approx((1 / 5) / (1 / 5 + 2 / 45))
    assert inverse_distance_scores(ray, [], eps=5.0) == []
