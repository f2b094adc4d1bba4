"""A user's own domain, end to end, the way docs/domains.md walks it: a domain file ->
`data generate --domain` -> `train` (the model directory carries its domain) -> a story on
that domain passes with `test --model DIR`, and `predict` speaks the domain's verbs.

This checks the pipeline, not the accuracy: the domain is tiny (tests/data/tiny_domain),
the encoder a tiny random BERT laid out like the MiniLM wheel (tests/minilm_tiny.py) and the
training budget a few hundred steps, so the whole path runs in seconds in CI.
"""
from __future__ import annotations

import io
import json
import re
from pathlib import Path

from dialog_agent.nlu.minilm import encoder as minilm
from dialog_agent.nlu.minilm.encoder import EncoderFiles, file_sha256
from tests.minilm_tiny import write_tiny_encoder

TINY_DOMAIN = Path(__file__).resolve().parent / "data" / "tiny_domain"

SCENE = {
    "objects": [
        {"id": 1, "label": "lamp", "bbox": [60, 200, 200, 380], "attributes": {"colour": "yellow"}},
        {"id": 2, "label": "phone", "bbox": [260, 300, 330, 380], "attributes": {"colour": "black"}},
        {"id": 3, "label": "phone", "bbox": [400, 300, 470, 380], "attributes": {"colour": "white"}},
    ],
    "width": 640,
    "height": 480,
}

STORY = """\
name: the tiny domain's own skill and its own question
domain: {domain}
scene: desk.json
turns:
  - point: [1]
  - user: "charge this"
    expect_call: "charge #lamp"
    expect_grounded: 1
    expect_state: resolved
  - point: [2, 3]
  - user: "bring me that"
    expect: "Which of the phones do you mean?"
    expect_state: awaiting_clarification
  - user: "the white one"
    expect_call: "carry #phone"
    expect_grounded: 3
"""


def _encoder_for(data: Path, directory: Path) -> EncoderFiles:
    """The tiny encoder with the dataset's words in its vocabulary, as the pinned wheel."""
    words: set[str] = set()
    for name in ("train.jsonl", "validation.jsonl"):
        for line in (data / name).read_text(encoding="utf-8").splitlines():
            words.update(re.findall(r"[a-z0-9]+", json.loads(line)["source"].lower()))
    write_tiny_encoder(directory, words=words, max_positions=128)
    return EncoderFiles(directory, file_sha256(directory / "model.safetensors"))


def test_a_tiny_domain_goes_from_its_file_to_a_passing_story(tmp_path, monkeypatch, capsys):
    from cli.main import main

    data, model = tmp_path / "data", tmp_path / "model"
    assert main(["data", "generate", "--domain", str(TINY_DOMAIN), "--out", str(data), "--size", "600",
                 "--val-size", "40", "--seed", "0", "--no-hf"]) == 0
    files = _encoder_for(data, tmp_path / "encoder")
    monkeypatch.setattr(minilm, "package_files", lambda: files)
    assert main([
        "train", "--kind", "minilm", "--domain", str(TINY_DOMAIN), "--data", str(data), "--out", str(model),
        "--cache-dir", str(tmp_path / "cache"), "--max-steps", "400", "--eval-every", "400",
        "--batch-size", "32", "--d-model", "64", "--d-ff", "128", "--heads", "2", "--warmup-steps", "10",
        "--dropout", "0", "--lr", "3e-3", "--feature-layers", "1,2", "--no-progress"]) == 0
    card = json.loads((model / "model_card.json").read_text(encoding="utf-8"))
    assert (model / "domain" / "domain.yaml").is_file()  # the model directory carries its domain
    assert card["domain"]["name"] == "tiny"

    stories = tmp_path / "stories"
    stories.mkdir()
    (stories / "desk.json").write_text(json.dumps(SCENE), encoding="utf-8")
    (stories / "desk_story.yaml").write_text(STORY.format(domain=TINY_DOMAIN), encoding="utf-8")
    capsys.readouterr()
    assert main(["test", str(stories / "desk_story.yaml"), "--model", str(model)]) == 0, capsys.readouterr().out

    monkeypatch.setattr("sys.stdin", io.StringIO("yes | lamp | charge this\nno |  | recycle the crate\n"))
    capsys.readouterr()
    assert main(["predict", "--model", str(model)]) == 0
    assert capsys.readouterr().out.splitlines()[:2] == ["charge #lamp", "recycle crate"]


def test_t5_training_for_another_domain_is_refused_in_one_line(tmp_path, capsys):
    """--kind t5 decodes the kitchen's verbs only: a workbench run must fail before training,
    not write a model that is later read with the kitchen's API."""
    from cli.main import main

    data = tmp_path / "data"
    assert main(["data", "generate", "--domain", "workbench", "--out", str(data), "--size", "40",
                 "--val-size", "4", "--seed", "0", "--no-hf"]) == 0
    capsys.readouterr()  # the dataset's meta.json names the workbench
    assert main(["train", "--kind", "t5", "--data", str(data), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err.strip()
    assert "--kind t5 trains for the kitchen domain only" in error and "not workbench" in error
    assert "\n" not in error and not (tmp_path / "out").exists()
