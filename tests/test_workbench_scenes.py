"""The workbench domain's demo scenes: valid for the workbench (its labels, not COCO's), their
pictures show each object in its declared colour, and they are what the script draws."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from dialog_agent.clarifiers.colours import colour_profile, dominant_colour
from dialog_agent.domains import load_domain
from dialog_agent.perception.scene_file import SceneFileError, load_scene

REPO = Path(__file__).resolve().parents[1]
SCENES = REPO / "dialog_agent" / "domains" / "workbench" / "scenes"
SCENE_FILES = sorted(SCENES.glob("*.json"))


def _script():
    spec = importlib.util.spec_from_file_location("make_workbench_scenes", REPO / "scripts" / "make_workbench_scenes.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_scenes_the_stories_need_are_shipped():
    assert {p.stem for p in SCENE_FILES} == {"drill_and_screwdrivers", "toolbox_bench", "two_batteries"}


@pytest.mark.parametrize("path", SCENE_FILES, ids=lambda p: p.stem)
def test_scene_holds_workbench_labels_and_shows_their_colours(path):
    scene = load_scene(path, load_domain("workbench"))
    data = json.loads(path.read_text(encoding="utf-8"))
    image = Image.open(path.parent / data["image"]).convert("RGB")
    assert {obj.label for obj in scene.objects} <= set(load_domain("workbench").labels)
    for obj in data["objects"]:
        assert dominant_colour(colour_profile(image, obj["bbox"])) == obj["attributes"]["colour"], obj
    with pytest.raises(SceneFileError):  # a workbench scene is no kitchen scene
        load_scene(path)


def test_committed_scenes_match_the_script(tmp_path):
    module = _script()
    for scene in module.WORKBENCH_SCENES:
        json_path, png = module.write_scene(scene, tmp_path)
        committed = SCENES / f"{scene.name}.json"
        assert json.loads(json_path.read_text()) == json.loads(committed.read_text())
        fresh = np.asarray(Image.open(png).convert("RGB"))
        shipped = np.asarray(Image.open(committed.with_suffix(".png")).convert("RGB"))
        assert np.array_equal(fresh, shipped), f"{scene.name}.png is stale: rerun the script"
