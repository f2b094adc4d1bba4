"""Scene files (the JSON contract): demo scenes load, every wrong field is named in one line,
and the provider reports the scene's pointing once, then simulated gestures."""
import json

import pytest
from PIL import Image

from dialog_agent.perception.scene_file import MAX_OBJECTS, MAX_POINTED, SceneFileError, SceneFileProvider, load_scene
from dialog_agent.perception.scene_image import MAX_SIDE
from dialog_agent.scenes import demo_scene_path, list_demo_scenes

GOOD = {
    "image": "table.png",
    "objects": [
        {"id": 1, "label": "apple", "bbox": [10, 10, 50, 50]},
        {"id": 2, "label": "cup", "bbox": [60, 10, 90, 50], "attributes": {"colour": "red"}},
        {"id": 3, "label": "Cup", "bbox": [100, 10, 130, 50], "score": 0.4},
    ],
    "pointed": [2, 3],
}


def write(tmp_path, data, name="scene.json", image=True):
    if image:
        Image.new("RGB", (160, 80)).save(tmp_path / "table.png")
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data), encoding="utf-8")
    return path


def with_change(**changes):
    data = json.loads(json.dumps(GOOD))
    data.update(changes)
    return data


def object_change(index, **changes):
    data = json.loads(json.dumps(GOOD))
    data["objects"][index].update(changes)
    return data


def test_valid_scene_loads_with_image_relative_to_the_file(tmp_path):
    scene = load_scene(write(tmp_path, GOOD))
    assert scene.image == (tmp_path / "table.png").resolve()
    assert [(o.id, o.label) for o in scene.objects] == [(1, "apple"), (2, "cup"), (3, "cup")]
    assert scene.objects[1].attributes == {"colour": "red"}
    assert scene.objects[2].score == 0.4
    assert scene.objects[0].bbox == (10.0, 10.0, 50.0, 50.0)
    assert scene.pointing is True and scene.pointed == (2, 3)


def test_pointing_defaults_to_whether_anything_is_pointed(tmp_path):
    scene = load_scene(write(tmp_path, with_change(pointed=[])))
    assert scene.pointing is False
    scene = load_scene(write(tmp_path, with_change(pointed=[], pointing=True)))
    assert scene.pointing is True  # a gesture that hits nothing


@pytest.mark.parametrize("data, message", [
    (with_change(objects=[{"id": 1, "label": "apple", "bbox": [1, 2, 3]}]),
     "scene.json: objects[0].bbox: expected 4 numbers x1 y1 x2 y2"),
    (object_change(2, bbox=[10, 10, 5, 50]), "objects[2].bbox: expected x1 < x2 and y1 < y2"),
    (object_change(1, bbox=[1, 2, "3", 4]), "objects[1].bbox: expected 4 numbers"),
    (object_change(0, label="mug"), "objects[0].label: expected a COCO label"),
    (object_change(0, label=""), "objects[0].label: expected a COCO label"),
    (object_change(1, id="2"), "objects[1].id: expected a non-negative integer"),
    (object_change(1, id=1), "objects[1].id: expected a unique id, 1 is used twice"),
    (object_change(0, colour="red"), "objects[0].colour: unknown field"),
    (object_change(0, attributes="red"), "objects[0].attributes: expected an object"),
    (object_change(0, score=1.5), "objects[0].score: expected a number between 0 and 1"),
    (with_change(pointed=[2, 9]), "pointed[1]: expected the id of an object (valid ids: 1, 2, 3), got 9"),
    (with_change(pointed=[2, 2]), "pointed[1]: id 2 is listed twice"),
    (with_change(pointed="2"), "pointed: expected a list of object ids"),
    (with_change(pointing="yes"), "pointing: expected true or false"),
    (with_change(objects={"id": 1}), "objects: expected a list of objects"),
    (with_change(image="missing.png"), "image: file 'missing.png' does not exist"),
    (with_change(poined=[1]), "scene.json: poined: unknown field"),
    ({"pointed": []}, "scene.json: objects: missing"),
    ([1, 2], "scene.json: expected a JSON object"),
])
def test_wrong_fields_are_named_in_one_line(tmp_path, data, message):
    path = write(tmp_path, data)
    with pytest.raises(SceneFileError) as error:
        load_scene(path)
    text = str(error.value)
    assert message in text
    assert str(path) in text and "\n" not in text


def test_invalid_json_names_line_and_column(tmp_path):
    path = write(tmp_path, '{\n  "objects": [\n    {"id": 1,, }\n  ]\n}')
    with pytest.raises(SceneFileError, match=r"scene.json: line 3 column \d+: invalid JSON"):
        load_scene(path)


def test_missing_file(tmp_path):
    with pytest.raises(SceneFileError, match="no such scene file"):
        load_scene(tmp_path / "nope.json")


def test_every_demo_scene_loads_and_has_an_image():
    names = list_demo_scenes()
    assert {"kitchen_table", "two_cups", "fruit_bowl"} <= set(names)
    for name in names:
        scene = load_scene(demo_scene_path(name))
        assert scene.image is not None and scene.image.is_file()
        assert all(entry.image == str(scene.image) for entry in scene.objects)


def test_provider_reports_the_scene_pointing_once_then_simulated_gestures(tmp_path):
    provider = SceneFileProvider(write(tmp_path, GOOD))
    first = provider.poll(5.0)
    assert first.pointing is True and [c.id for c in first.candidates] == [2, 3]
    assert first.candidates[0].last_seen == 5.0
    assert provider.poll(6.0) is None
    provider.point([1], at=7.0)
    assert provider.poll(6.5) is None  # not yet
    update = provider.poll(7.0)
    assert [c.id for c in update.candidates] == [1] and update.at == 7.0
    provider.point([], at=8.0)  # p = no
    provider.point([], at=8.5, pointing=True)  # pointing at nothing
    newest = provider.poll(9.0)  # older pending updates are superseded
    assert newest.at == 8.5 and newest.pointing and newest.candidates == ()
    assert provider.image_path() == str((tmp_path / "table.png").resolve())
    assert len(provider.objects()) == 3


def test_provider_rejects_unknown_ids_naming_the_valid_ones(tmp_path):
    provider = SceneFileProvider(write(tmp_path, GOOD))
    with pytest.raises(ValueError, match=r"no object with id 7 .*valid ids: 1, 2, 3"):
        provider.point([2, 7], at=1.0)


@pytest.mark.parametrize("text, message", [
    ("[" * 100_000 + "]" * 100_000, "invalid JSON (nested too deeply)"),
    ('{"objects": [{"id": ' + "9" * 5000 + ', "label": "cup", "bbox": [1, 2, 3, 4]}]}',
     "invalid JSON (Exceeds the limit"),
    ('{"objects": [{"id": ' + "9" * 50 + ', "label": "cup", "bbox": [1, 2, 3, 4]}]}',
     "objects[0].id: expected a non-negative integer"),
    ('{"objects": [{"id": 1, "label": "cup", "bbox": [1, 2, NaN, 4]}]}',
     "objects[0].bbox: expected 4 numbers"),
    ('{"objects": [{"id": 1, "label": "cup", "bbox": [1, 2, 3, 4], "score": Infinity}]}',
     "objects[0].score: expected a number between 0 and 1"),
    ('{"objects": [{"id": 1, "label": "cup", "bbox": [1, 2, 3, 4], '
     '"attributes": {"colour": ' + "[" * 500 + "]" * 500 + '}}]}', "objects[0].attributes: expected"),
    ('{"objects": [], "pointed": [' + ", ".join(["1"] * 5000) + ']}',
     f"pointed: expected a list of object ids (at most {MAX_POINTED})"),
    ('{"image": "\\u0000", "objects": []}', "image: unusable file name"),
])
def test_hostile_scene_files_are_one_bounded_line(tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(SceneFileError) as error:
        load_scene(path)
    text = str(error.value)
    assert message in text and str(path) in text
    assert "\n" not in text and len(text) < len(str(path)) + 300


def test_a_scene_that_is_not_utf8_is_one_line(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(GOOD), encoding="utf-16")
    with pytest.raises(SceneFileError, match="expected a UTF-8 text file.*UTF-16"):
        load_scene(path)


def test_the_most_objects_load_and_one_more_is_refused(tmp_path):
    objects = [{"id": i, "label": "cup", "bbox": [i, 1, i + 5, 9]} for i in range(MAX_OBJECTS)]
    scene = load_scene(write(tmp_path, {"objects": objects, "pointed": list(range(MAX_POINTED))},
                             image=False))
    assert len(SceneFileProvider(scene).poll(0.0).candidates) == MAX_POINTED
    objects.append({"id": MAX_OBJECTS, "label": "cup", "bbox": [1, 1, 5, 9]})
    with pytest.raises(SceneFileError, match=f"objects: expected a list of objects \\(at most {MAX_OBJECTS}\\)"):
        load_scene(write(tmp_path, {"objects": objects}, image=False))


# ----------------------------------------------------------------- the image, as the chat draws it

@pytest.mark.parametrize("image, message", [
    ("/etc/passwd", "image: expected a file name relative to the scene's folder, got the absolute path '/etc/passwd'"),
    ("../../etc/hostname", "image: expected a file inside the scene's folder"),
    ("sub/../../table.png", "image: expected a file inside the scene's folder"),
    ("notes.txt", "image: 'notes.txt' is not an image PIL can read"),
    ("wide.png", f"image: 'wide.png' is {MAX_SIDE + 1}x1 pixels; at most {MAX_SIDE}x{MAX_SIDE}"),
])
def test_an_image_must_be_a_bounded_image_inside_the_scenes_folder(tmp_path, image, message):
    folder = tmp_path / "scenes"
    folder.mkdir()
    (folder / "notes.txt").write_text("no picture at all")
    Image.new("RGB", (MAX_SIDE + 1, 1)).save(folder / "wide.png")
    Image.new("RGB", (160, 80)).save(tmp_path / "table.png")  # exists, but outside the folder
    path = write(folder, with_change(image=image), image=False)
    with pytest.raises(SceneFileError) as error:
        load_scene(path)
    assert message in str(error.value) and "\n" not in str(error.value)


def test_an_image_in_a_subfolder_of_the_scene_is_fine(tmp_path):
    (tmp_path / "pictures").mkdir()
    Image.new("RGB", (160, 80)).save(tmp_path / "pictures" / "table.png")
    scene = load_scene(write(tmp_path, with_change(image="pictures/table.png"), image=False))
    assert scene.image == (tmp_path / "pictures" / "table.png").resolve()


@pytest.mark.parametrize("bbox, image, message", [
    ([10, 10, 161, 50], True, "objects[0].bbox: expected a box within the image (160x80 pixels)"),
    ([10, 10, 50, 81], True, "objects[0].bbox: expected a box within the image (160x80 pixels)"),
    ([0, 0, 20000, 20000], False, f"objects[0].bbox: expected a box within the drawing bound "
                                  f"({MAX_SIDE}x{MAX_SIDE} pixels)"),
    ([0, 0, 1e308, 5], False, "objects[0].bbox: expected a box within the drawing bound"),
])
def test_boxes_must_lie_within_the_image_or_the_drawing_bound(tmp_path, bbox, image, message):
    data = object_change(0, bbox=bbox)
    if not image:
        del data["image"]
    with pytest.raises(SceneFileError) as error:
        load_scene(write(tmp_path, data, image=image))
    assert message in str(error.value)


def test_a_scene_without_an_image_uses_its_width_and_height_as_the_bound(tmp_path):
    data = {"objects": [{"id": 1, "label": "cup", "bbox": [0, 0, 300, 10]}], "width": 200}
    with pytest.raises(SceneFileError, match=r"within the drawing bound \(200x8192 pixels\)"):
        load_scene(write(tmp_path, data, image=False))
