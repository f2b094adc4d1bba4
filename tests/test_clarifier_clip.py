"""The CLIP clarifier's real loading and cropping path, on a tiny random open_clip model.

The weights are random, so these tests check the plumbing (local files only, safetensors or
weights-only .pt, crops from the boxes, scores per candidate, the threshold), not accuracy.
"""
from __future__ import annotations

import json
import logging
import pickle
from dataclasses import replace

import numpy as np
import open_clip
import pytest
import torch
from PIL import Image
from safetensors.torch import save_file

from dialog_agent.cache import SeenObject
from dialog_agent.clarifiers import make_clarifier
from dialog_agent.clarifiers.attribute import AttributeClarifier
from dialog_agent.clarifiers.clip import ClipClarifier, ClipWeightsMissing, crop_box
from dialog_agent.scenes import demo_scene_path

TINY_CONFIG = {
    "embed_dim": 32,
    "vision_cfg": {"image_size": 32, "layers": 2, "width": 64, "head_width": 32, "patch_size": 8},
    "text_cfg": {"context_length": 16, "vocab_size": 49408, "width": 64, "heads": 2, "layers": 2},
}


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """A random tiny CLIP saved like a real one: a model config file + its weights."""
    folder = tmp_path_factory.mktemp("tiny_clip")
    config = folder / "tiny-clip-test.json"
    config.write_text(json.dumps(TINY_CONFIG))
    open_clip.add_model_config(config)
    torch.manual_seed(0)
    model = open_clip.create_model("tiny-clip-test")
    state = {k: v.contiguous() for k, v in model.state_dict().items()}
    weights = folder / "tiny.safetensors"
    save_file(state, str(weights))
    return {"config": str(config), "weights": str(weights), "state": state, "folder": folder}


def scene(name):
    path = demo_scene_path(name)
    data = json.loads(path.read_text())
    return [SeenObject.from_dict(o) for o in data["objects"]], str(path.parent / data["image"])


def test_loads_the_saved_weights_through_open_clip(tiny):
    clarifier = make_clarifier("clip", clip_model=tiny["config"], clip_checkpoint=tiny["weights"])
    assert isinstance(clarifier, ClipClarifier) and clarifier.name == "clip"
    loaded = clarifier.model.state_dict()
    assert set(loaded) == set(tiny["state"])
    for key, value in tiny["state"].items():
        assert torch.equal(loaded[key], value), key


def test_scores_every_candidate_and_keeps_by_threshold(tiny):
    candidates, image = scene("kitchen_table")
    clarifier = ClipClarifier.from_pretrained(tiny["config"], checkpoint=tiny["weights"])
    result = clarifier.clarify("the green cup", candidates, image)
    assert set(result.scores) == {c.id for c in candidates}
    assert sum(result.scores.values()) == pytest.approx(1.0, abs=1e-5)
    assert set(result.kept) <= set(result.scores)
    assert all(result.scores[i] >= clarifier.threshold for i in result.kept)
    assert all(result.scores[i] < clarifier.threshold for i in set(result.scores) - set(result.kept))

    keep_all = ClipClarifier(clarifier.model, clarifier.preprocess, clarifier.tokenizer, threshold=0.0)
    assert keep_all.clarify("the green cup", candidates, image).kept == tuple(c.id for c in candidates)
    keep_none = ClipClarifier(clarifier.model, clarifier.preprocess, clarifier.tokenizer, threshold=1.01)
    assert keep_none.clarify("the green cup", candidates, image).kept == ()
    only_best = ClipClarifier(clarifier.model, clarifier.preprocess, clarifier.tokenizer,
                              threshold=0.0, relative=1.0)
    best = max(result.scores, key=result.scores.get)
    assert only_best.clarify("the green cup", candidates, image).kept == (best,)


def test_cosine_scores_are_raw_similarities(tiny):
    candidates, image = scene("two_cups")
    clarifier = ClipClarifier.from_pretrained(tiny["config"], checkpoint=tiny["weights"],
                                              score="cosine", threshold=-1.0)
    result = clarifier.clarify("the red one", candidates, image)
    assert all(-1.0 <= s <= 1.0 for s in result.scores.values())
    assert result.kept == (1, 2)


def test_scores_follow_the_crops_not_the_ids(tiny):
    candidates, image = scene("two_cups")
    clarifier = ClipClarifier.from_pretrained(tiny["config"], checkpoint=tiny["weights"])
    first = clarifier.clarify("the red one", candidates, image).scores
    swapped = [replace(candidates[0], bbox=candidates[1].bbox), replace(candidates[1], bbox=candidates[0].bbox)]
    second = clarifier.clarify("the red one", swapped, image).scores
    assert first[1] != pytest.approx(first[2])
    assert second[1] == pytest.approx(first[2], abs=1e-5)
    assert second[2] == pytest.approx(first[1], abs=1e-5)


def test_crops_are_the_boxes_clipped_to_the_picture():
    _, image_path = scene("two_cups")
    image = Image.open(image_path).convert("RGB")
    crop = crop_box(image, (170, 220, 290, 370))
    assert crop.size == (120, 150)
    assert np.array_equal(np.asarray(crop), np.asarray(image)[220:370, 170:290])
    assert crop_box(image, (600, 400, 900, 700)).size == (40, 80)
    assert crop_box(image, (10, 10, 10, 10)).size == (1, 1)


def test_a_weights_only_pt_checkpoint_loads(tiny):
    pt = tiny["folder"] / "tiny.pt"
    torch.save(tiny["state"], pt)
    clarifier = make_clarifier("clip", clip_model=tiny["config"], clip_checkpoint=str(pt))
    assert isinstance(clarifier, ClipClarifier)


class _NotWeights:
    pass


def test_a_pickled_object_is_refused_and_the_attribute_clarifier_takes_over(tiny, caplog):
    bad = tiny["folder"] / "bad.pt"
    with open(bad, "wb") as handle:
        pickle.dump({"state_dict": _NotWeights()}, handle, protocol=2)
    with caplog.at_level(logging.INFO):
        clarifier = make_clarifier("clip", clip_model=tiny["config"], clip_checkpoint=str(bad))
    assert isinstance(clarifier, AttributeClarifier)
    assert "CLIP unavailable" in clarifier.fallback_reason
    assert "pickled objects" in clarifier.fallback_reason
    assert any("CLIP unavailable" in r.getMessage() for r in caplog.records)


@pytest.mark.parametrize("options", [
    {"clip_checkpoint": "no/such/file.safetensors"},
    {"clip_pretrained": "openai"},  # a real tag, but not in the (empty) cache: never downloaded
    {"clip_pretrained": "no-such-tag"},
    {"clip_model": "no-such-model", "clip_pretrained": "openai"},
])
def test_missing_weights_fall_back_with_a_warning(tmp_path, caplog, options):
    with caplog.at_level(logging.INFO):
        clarifier = make_clarifier("clip", cache_dir=str(tmp_path), **options)
    assert isinstance(clarifier, AttributeClarifier)
    assert clarifier.fallback_reason and clarifier.warnings == [clarifier.fallback_reason]
    assert "CLIP unavailable" in caplog.text
    candidates, image = scene("two_cups")
    assert clarifier.clarify("the green one", candidates, image).kept == (2,)


def test_the_default_is_the_attribute_clarifier_and_kinds_are_checked():
    assert make_clarifier().name == "attribute"
    with pytest.raises(ValueError, match="attribute, clip"):
        make_clarifier("yolo")


def test_local_dir_models_load(tiny, tmp_path):
    folder = tmp_path / "clip"
    folder.mkdir()
    (folder / "open_clip_config.json").write_text(json.dumps({"model_cfg": TINY_CONFIG}))
    save_file(tiny["state"], str(folder / "open_clip_model.safetensors"))
    clarifier = make_clarifier("clip", clip_model=f"local-dir:{folder}")
    assert isinstance(clarifier, ClipClarifier)
    assert torch.equal(clarifier.model.state_dict()["logit_scale"], tiny["state"]["logit_scale"])


def test_without_a_picture_the_attribute_clarifier_answers(tiny):
    candidates, _ = scene("two_cups")
    clarifier = make_clarifier("clip", clip_model=tiny["config"], clip_checkpoint=tiny["weights"])
    result = clarifier.clarify("the green one", candidates, None)
    assert result.kept == (2,) and "no image" in result.reason
    assert clarifier.clarify("   ", candidates, None).kept == ()


def test_position_words_go_to_the_attribute_clarifier(tiny):
    candidates, image = scene("two_cups")
    clarifier = make_clarifier("clip", clip_model=tiny["config"], clip_checkpoint=tiny["weights"])
    result = clarifier.clarify("the one on the right", candidates, image)
    assert result.kept == (2,) and "attribute" in result.reason
    clip_only = ClipClarifier(clarifier.model, clarifier.preprocess, clarifier.tokenizer,
                              fallback=clarifier.fallback, spatial_words=False)
    assert clip_only.clarify("the one on the right", candidates, image).reason.startswith("CLIP")
