"""The attribute clarifier on the demo scenes' pixels: colours, positions, sizes, order,
labels, negation, and keeping nothing when nothing was understood."""
from __future__ import annotations

import json
from dataclasses import replace

import pytest

from dialog_agent.cache import SeenObject
from dialog_agent.clarifiers.attribute import AttributeClarifier
from dialog_agent.scenes import demo_scene_path


def scene(name: str) -> tuple[list[SeenObject], str]:
    path = demo_scene_path(name)
    data = json.loads(path.read_text())
    return [SeenObject.from_dict(o) for o in data["objects"]], str(path.parent / data["image"])


@pytest.fixture(scope="module")
def clarifier() -> AttributeClarifier:
    return AttributeClarifier()


def kept(clarifier, name, text, ids=None):
    candidates, image = scene(name)
    if ids is not None:
        candidates = [c for c in candidates if c.id in ids]
    return clarifier.clarify(text, candidates, image).kept


@pytest.mark.parametrize("text, expected", [
    ("the green one", (2,)), ("the red cup", (1,)), ("GREEN!", (2,)),
    ("the greenish one please", (2,)), ("not the red one", (2,)), ("the one that isn't green", (1,)),
    ("no, the green one", (2,)), ("no red ones", (2,)), ("not this one, the green one", (2,)),
    ("not the green one but the red one", (1,)), ("the red one, not the green one", (1,)),
])
def test_colour_words_keep_the_cups_of_that_colour(clarifier, text, expected):
    assert kept(clarifier, "two_cups", text) == expected


def test_colours_come_from_the_pixels_not_the_scene_attributes(clarifier):
    candidates, image = scene("two_cups")
    # The scene file lies about the colours; the pixels (red cup = id 1) must win.
    lying = [replace(c, attributes={"colour": "green" if c.id == 1 else "red"}) for c in candidates]
    assert clarifier.clarify("the green one", lying, image).kept == (2,)
    # Without a picture the scene's attributes are all there is.
    assert clarifier.clarify("the green one", lying, None).kept == (1,)


def test_unknown_colours_keep_nothing_without_pixels_or_attributes(clarifier):
    candidates, _ = scene("two_cups")
    bare = [replace(c, attributes={}) for c in candidates]
    result = clarifier.clarify("the green one", bare, None)
    assert result.kept == () and "colour=green" in result.reason


@pytest.mark.parametrize("text, expected", [
    ("the left one", (1,)), ("the one on the right", (3,)), ("the middle bowl", (2,)),
    ("the bigger one", (2,)), ("the biggest bowl", (2,)), ("the smallest", (1,)),
    ("the second one", (2,)), ("the first", (1,)), ("the last bowl", (3,)),
    ("the second from the right", (2,)), ("the third one", (3,)),
    ("the white ones", (1, 3)), ("the small white bowl", (1,)), ("the bigger white one", (3,)),
    ("the white one on the right", (3,)), ("not the left one", (2, 3)),
])
def test_position_size_and_order_among_three_bowls(clarifier, text, expected):
    assert kept(clarifier, "three_bowls", text) == expected


def test_left_and_right_are_relative_to_the_remaining_candidates(clarifier):
    # Bowls 2 and 3 only: the blue one (id 2) is now the left one.
    assert kept(clarifier, "three_bowls", "the left one", ids={2, 3}) == (2,)
    assert kept(clarifier, "kitchen_table", "the left bowl") == (5,)
    assert kept(clarifier, "kitchen_table", "the right cup") == (4,)


@pytest.mark.parametrize("text, expected", [
    ("the cup", (3, 4)), ("the cups", (3, 4)), ("the bowl", (5, 6)), ("the knife", (7,)),
    ("the red one", (1, 3)), ("the red cup", (3,)), ("the blue bowl", (6,)),
    ("the fruit", (1, 2)), ("the yellow fruit", (2,)), ("the bottle", (8,)),
])
def test_labels_and_colours_on_the_kitchen_table(clarifier, text, expected):
    assert kept(clarifier, "kitchen_table", text) == expected


def test_orange_is_the_fruit_or_the_colour(clarifier):
    assert kept(clarifier, "fruit_bowl", "the orange") == (2,)
    assert kept(clarifier, "fruit_bowl", "the yellow one") == (3,)
    assert kept(clarifier, "office_desk", "the cell phone") == (2,)


def test_a_label_none_of_the_candidates_has_keeps_nothing(clarifier):
    candidates, image = scene("kitchen_table")
    result = clarifier.clarify("the fork", candidates, image)
    assert result.kept == () and "fork" in result.reason


@pytest.mark.parametrize("text", ["", "hmm", "I don't know", "whatever you like"])
def test_nothing_understood_keeps_nothing_and_says_why(clarifier, text):
    candidates, image = scene("two_cups")
    result = clarifier.clarify(text, candidates, image)
    assert result.kept == () and result.understood == ()
    assert "understood" in result.reason
    assert set(result.scores) == {1, 2}


def test_kept_candidates_score_above_the_rest(clarifier):
    candidates, image = scene("kitchen_table")
    result = clarifier.clarify("the big red one", candidates, image)
    assert result.kept == (3,)
    best = max(result.scores, key=result.scores.get)
    assert best == 3
    assert all(result.scores[3] > s for i, s in result.scores.items() if i != 3)
    # The apple is red but small: it should rank above candidates of other colours.
    assert result.scores[1] > result.scores[4]


def test_an_unreadable_image_falls_back_on_the_attributes(clarifier, tmp_path):
    candidates, _ = scene("two_cups")
    assert clarifier.clarify("the green one", candidates, str(tmp_path / "missing.png")).kept == (2,)


def test_the_clarifier_bench_reports_latencies(tmp_path):
    import argparse

    from dialog_agent.bench import clarifier as bench

    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    out = tmp_path / "bench.json"
    args = parser.parse_args(["--calls", "5", "--cold", "2", "--no-clip", "--scene", "two_cups",
                              "--json", str(out)])
    assert bench.run(args) == 0
    numbers = json.loads(out.read_text())
    assert numbers["candidates"] == 2
    assert numbers["attribute"]["warm"]["n"] == 5 and numbers["attribute"]["warm"]["p95_ms"] > 0
    with pytest.raises(bench.BenchError, match="no_such_scene: no such file or demo scene"):
        bench.run(parser.parse_args(["--scene", "no_such_scene", "--no-clip"]))


def test_a_colour_nobody_has_exactly_falls_back_on_near_colours(clarifier, tmp_path):
    from PIL import Image, ImageDraw

    # A photo-like scene: a bowl in shade (light grey, not white) beside a red cup.
    image = Image.new("RGB", (200, 100), (176, 132, 88))
    draw = ImageDraw.Draw(image)
    draw.ellipse((10, 20, 90, 80), fill=(170, 172, 175))
    draw.rectangle((120, 20, 180, 80), fill=(210, 30, 35))
    path = tmp_path / "shade.png"
    image.save(path)
    candidates = [SeenObject(1, "bowl", (10, 20, 90, 80)), SeenObject(2, "cup", (120, 20, 180, 80))]
    result = clarifier.clarify("the white one", candidates, str(path))
    assert result.kept == (1,) and "near" in result.reason
    # A colour that is there exactly never widens: "the grey one" is only the bowl too,
    # and "the green one" (no neighbours) keeps nothing.
    assert clarifier.clarify("the grey one", candidates, str(path)).kept == (1,)
    assert clarifier.clarify("the green one", candidates, str(path)).kept == ()
