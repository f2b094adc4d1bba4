"""`dialog-agent data generate|stats`: one-line errors on bad input, tables on good input."""
import json
import shutil
from pathlib import Path

import pytest

from cli.main import main
from dialog_agent.lexicon import resolve_hint
from dialog_agent.paths import epic_dir
from nlu_data.generate import DEFAULT_TRAIN_SIZE, default_val_size

SMALL = ["--size", "140", "--val-size", "14", "--no-hf"]


def copy_epic(tmp_path: Path) -> Path:
    target = tmp_path / "epic"
    shutil.copytree(epic_dir(), target)
    return target


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "Traceback" not in err, err
    return err


def test_missing_narration_file_names_it(tmp_path, capsys):
    epic = copy_epic(tmp_path)
    (epic / "validation_narrations.csv").unlink()
    assert main(["data", "generate", "--out", str(tmp_path / "out"), "--epic-dir", str(epic), *SMALL]) == 2
    err = one_line_error(capsys)
    assert "validation_narrations.csv" in err and "not found" in err
    assert not (tmp_path / "out").exists()


def test_malformed_line_names_file_and_line(tmp_path, capsys):
    epic = copy_epic(tmp_path)
    path = epic / "train_narrations.csv"
    lines = path.read_text().splitlines()
    lines[6] = 'take cup,take,zero,"[\'cup\']",[13]'
    path.write_text("\n".join(lines) + "\n")
    assert main(["data", "generate", "--out", str(tmp_path / "out"), "--epic-dir", str(epic), *SMALL]) == 2
    err = one_line_error(capsys)
    assert "train_narrations.csv:7" in err and "verb_class" in err


def test_broken_list_column_is_reported(tmp_path, capsys):
    epic = copy_epic(tmp_path)
    path = epic / "validation_narrations.csv"
    lines = path.read_text().splitlines()
    lines[2] = "take paper,take,0,['paper',[49]"
    path.write_text("\n".join(lines) + "\n")
    assert main(["data", "generate", "--out", str(tmp_path / "out"), "--epic-dir", str(epic), *SMALL]) == 2
    assert "validation_narrations.csv:3" in one_line_error(capsys)


def test_existing_dataset_needs_overwrite(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["data", "generate", "--out", str(out), "--seed", "1", *SMALL]) == 0
    first = (out / "train.jsonl").read_bytes()
    capsys.readouterr()
    assert main(["data", "generate", "--out", str(out), "--seed", "2", *SMALL]) == 2
    err = one_line_error(capsys)
    assert str(out) in err and "--overwrite" in err
    assert (out / "train.jsonl").read_bytes() == first
    assert main(["data", "generate", "--out", str(out), "--seed", "2", "--overwrite", *SMALL]) == 0
    assert (out / "train.jsonl").read_bytes() != first
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.")]  # no temp leftovers


def test_overwrite_never_replaces_a_folder_of_other_files(tmp_path, capsys):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("keep me")
    assert main(["data", "generate", "--out", str(folder), "--overwrite", *SMALL]) == 2
    assert "holds no dataset" in one_line_error(capsys)
    assert (folder / "notes.txt").read_text() == "keep me"


def test_out_is_refused_before_anything_is_generated(tmp_path, capsys, monkeypatch):
    import nlu_data.generate

    def must_not_run(*args, **kwargs):
        raise AssertionError("generated before --out was checked")

    monkeypatch.setattr(nlu_data.generate, "generate_split", must_not_run)
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("keep me")
    assert main(["data", "generate", "--out", str(folder), *SMALL]) == 2
    assert "holds no dataset" in one_line_error(capsys)
    (tmp_path / "a-file").write_text("x")
    assert main(["data", "generate", "--out", str(tmp_path / "a-file"), *SMALL]) == 2
    assert "not a directory" in one_line_error(capsys)


def test_validation_size_follows_a_small_training_size(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["data", "generate", "--out", str(out), "--size", "700", "--no-hf"]) == 0
    meta = json.loads((out / "meta.json").read_text())
    assert meta["sizes"] == {"train": 700, "validation": 32}  # 3,000 * 700 / 65,716
    assert len((out / "validation.jsonl").read_text().splitlines()) == 32
    assert [default_val_size(n) for n in (1, 2000, DEFAULT_TRAIN_SIZE, 200_000)] == [1, 91, 3000, 3000]


def test_a_validation_set_larger_than_train_is_warned_about(tmp_path, capsys):
    args = ["data", "generate", "--out", str(tmp_path / "out"), "--size", "20", "--val-size", "30", "--no-hf"]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "warning: --val-size 30 is larger than the 20 training samples" in err


@pytest.mark.parametrize("option, value", [("--size", "many"), ("--size", "0"), ("--seed", "-1"),
                                           ("--val-size", "1.5"), ("--verb-balance", "2"),
                                           ("--verb-balance", "half")])
def test_bad_option_values_are_rejected(tmp_path, capsys, option, value):
    with pytest.raises(SystemExit) as stop:
        main(["data", "generate", "--out", str(tmp_path / "o"), option, value])
    assert stop.value.code == 2
    assert option in capsys.readouterr().err


def test_stats_prints_table_templates_and_diversity(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["data", "generate", "--out", str(out), *SMALL]) == 0
    capsys.readouterr()
    assert main(["data", "stats", str(out)]) == 0
    text = capsys.readouterr().out
    for needle in ("API call one entity w/o pointing", "Ambiguity resolution", "Total", "140",
                   "which_one_class", "point_or_describe", "utterance frames", "EPIC nouns",
                   "API verbs"):
        assert needle in text, needle
    assert main(["data", "stats", str(out), "--samples", "2"]) == 0
    text = capsys.readouterr().out
    assert "random samples" in text and text.count(" | ") >= 10


def test_stats_on_a_missing_or_broken_dataset(tmp_path, capsys):
    assert main(["data", "stats", str(tmp_path / "nothing")]) == 2
    assert "nothing" in one_line_error(capsys)
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "train.jsonl").write_text('{"source": 1}\nnot json\n')
    assert main(["data", "stats", str(tmp_path / "bad")]) == 2
    assert "train.jsonl:1" in one_line_error(capsys)


def test_hf_copy_is_a_dataset_dict(tmp_path):
    from datasets import load_from_disk

    out = tmp_path / "out"
    assert main(["data", "generate", "--out", str(out), "--size", "70", "--val-size", "7"]) == 0
    dd = load_from_disk(str(out / "hf"))
    assert dd["train"].num_rows == 70 and dd["validation"].num_rows == 7
    assert {"source", "meaning", "target", "category", "template", "narration"} <= set(dd["train"].column_names)


@pytest.mark.parametrize("noun, label", [("prong", "fork"), ("mug", "cup"), ("glass", "wine glass"),
                                         ("phone", "cell phone"), ("fridge", "refrigerator"),
                                         ("red mug", "cup"), ("bottle of water", "bottle"),
                                         ("knives", "knife"), ("chopping board", None),
                                         ("apple juice", None), ("television", "tv")])
def test_lexicon_maps_user_nouns_onto_coco(noun, label):
    assert resolve_hint(noun) == label
