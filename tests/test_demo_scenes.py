"""The shipped demo scenes: valid scene files whose pictures show what the JSON says."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from dialog_agent.clarifiers.colours import colour_profile, dominant_colour
from dialog_agent.domains import kitchen_domain
from dialog_agent.scenes import demo_scene_path, list_demo_scenes

REPO = Path(__file__).resolve().parents[1]


def _load(name: str) -> tuple[dict, Image.Image]:
    path = demo_scene_path(name)
    scene = json.loads(path.read_text())
    return scene, Image.open(path.parent / scene["image"]).convert("RGB")


def test_the_scenes_the_contract_names_are_shipped():
    names = list_demo_scenes()
    assert {"kitchen_table", "two_cups", "fruit_bowl", "three_bowls", "office_desk"} <= set(names)
    assert demo_scene_path("two_cups").name == "two_cups.json"


def test_an_unknown_scene_name_lists_the_known_ones():
    with pytest.raises(ValueError, match="two_cups"):
        demo_scene_path("no_such_scene")


@pytest.mark.parametrize("name", list_demo_scenes())
def test_scene_file_is_valid_and_small(name):
    scene, image = _load(name)
    png = demo_scene_path(name).parent / scene["image"]
    assert png.stat().st_size < 100_000
    ids = [obj["id"] for obj in scene["objects"]]
    assert len(ids) == len(set(ids))
    for obj in scene["objects"]:
        assert obj["label"] in kitchen_domain().labels
        x1, y1, x2, y2 = obj["bbox"]
        assert 0 <= x1 < x2 <= image.width and 0 <= y1 < y2 <= image.height
    assert set(scene["pointed"]) <= set(ids)
    assert scene["pointing"] == bool(scene["pointed"])


@pytest.mark.parametrize("name", list_demo_scenes())
def test_the_picture_shows_each_object_in_its_declared_colour(name):
    scene, image = _load(name)
    for obj in scene["objects"]:
        profile = colour_profile(image, obj["bbox"])
        assert dominant_colour(profile) == obj["attributes"]["colour"], (obj, profile)


def test_committed_files_match_the_generator(tmp_path):
    spec = importlib.util.spec_from_file_location("make_demo_scenes",
                                                  REPO / "scripts" / "make_demo_scenes.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    for scene in module.DEMO_SCENES.values():
        json_path, png = module.write_scene(scene, tmp_path)
        committed = demo_scene_path(scene.name)
        assert json.loads(json_path.read_text()) == json.loads(committed.read_text())
        fresh = np.asarray(Image.open(png).convert("RGB"))
        shipped = np.asarray(Image.open(committed.with_suffix(".png")).convert("RGB"))
        assert np.array_equal(fresh, shipped), f"{scene.name}.png is stale: rerun the script"
