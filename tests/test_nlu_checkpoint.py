"""Model directories and text encoding: one-line errors for bad checkpoints, robust inputs."""
import json

import pytest

from nlu_tiny_data import write_tiny_dataset

from cli.main import main
from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.model_input import normalize_source
from dialog_agent.nlu.t5.checkpoint import read_card
from dialog_agent.nlu.t5.encoding import Tokenizer, model_text_to_output, output_to_model_text


def test_missing_model_directory_is_a_one_line_error(tmp_path, capsys):
    assert main(["predict", "--model", str(tmp_path / "nope")]) == 2
    err = capsys.readouterr().err
    assert "does not exist" in err and len(err.strip().splitlines()) == 1


def test_directory_that_is_not_a_checkpoint(tmp_path):
    with pytest.raises(CheckpointError, match="not a dialog-agent NLU checkpoint"):
        read_card(tmp_path)


def test_checkpoint_of_the_wrong_kind(tmp_path):
    (tmp_path / "model_card.json").write_text(json.dumps({"kind": "yolo-detector"}))
    with pytest.raises(CheckpointError, match="yolo-detector"):
        read_card(tmp_path)


def test_incomplete_checkpoint_names_the_missing_file(tmp_path):
    (tmp_path / "model_card.json").write_text(json.dumps({"kind": "dialog-agent-t5-nlu", "target_field": "meaning"}))
    (tmp_path / "config.json").write_text("{}")
    with pytest.raises(CheckpointError, match="model.safetensors"):
        read_card(tmp_path)


def test_non_t5_config_is_refused(tmp_path, capsys):
    for name in ("model.safetensors", "spiece.model"):
        (tmp_path / name).write_bytes(b"x")
    (tmp_path / "model_card.json").write_text(json.dumps({"kind": "dialog-agent-t5-nlu", "target_field": "meaning"}))
    (tmp_path / "config.json").write_text(json.dumps({"model_type": "bert"}))
    assert main(["eval", "--model", str(tmp_path), "--data", str(tmp_path)]) == 2
    assert "model_type is 'bert'" in capsys.readouterr().err


@pytest.mark.parametrize("kind", ["minilm", "t5"])
def test_data_directory_without_dataset(tmp_path, capsys, kind):
    assert main(["train", "--kind", kind, "--data", str(tmp_path), "--out", str(tmp_path / "m"), "--no-progress"]) == 2
    assert "train.jsonl" in capsys.readouterr().err


@pytest.mark.parametrize("kind", ["minilm", "t5"])
def test_bad_dataset_line_is_named(tmp_path, capsys, kind):
    data = write_tiny_dataset(tmp_path / "data")
    with (data / "train.jsonl").open("a") as handle:
        handle.write('{"source": "no |  | x", "meaning": ""}\n')
    assert main(["train", "--kind", kind, "--data", str(data), "--out", str(tmp_path / "m"), "--no-progress"]) == 2
    assert "train.jsonl:73" in capsys.readouterr().err


def test_sources_are_normalized_and_hash_hints_split_for_the_model():
    assert normalize_source("YES |apple, Bowl,| Bring me THAT") == "yes | apple, bowl | bring me that"
    assert normalize_source("no | , | a | b") == "no |  | a | b"
    assert output_to_model_text("pour milk, #bowl") == "pour milk, # bowl"
    for text in ("carry #", "pour milk, #bowl", "insert #apple, bowl", "take #cell phone", "pour #, bowl"):
        assert model_text_to_output(output_to_model_text(text)) == text


def test_tokenizer_handles_words_and_symbols_it_never_saw(tmp_path):
    from training.tokenizer import train_tokenizer

    texts = ["no |  | bring me the cup", "yes | apple | take this", "carry # cup", "take # apple"] * 5
    tokenizer = Tokenizer(train_tokenizer(texts, tmp_path / "spiece.model", 300))
    for text in ("hand me the zucchini ü ☕", "Çok güzel"):
        ids = tokenizer.encode([text])[0]
        assert 2 not in ids  # no <unk>: byte fallback covers it
        assert tokenizer.decode(ids) == text


def _embedded_copy(tmp_path, config_change=None, card_change=None):
    """The embedded checkpoint with its config or card changed (weights linked, not copied)."""
    from dialog_agent.paths import EMBEDDED_NLU_DIR

    directory = tmp_path / "model"
    directory.mkdir()
    for name in ("model.safetensors", "spiece.model"):
        (directory / name).symlink_to(EMBEDDED_NLU_DIR / name)
    config = json.loads((EMBEDDED_NLU_DIR / "config.json").read_text())
    card = json.loads((EMBEDDED_NLU_DIR / "model_card.json").read_text())
    config = config_change if isinstance(config_change, list) else {**config, **(config_change or {})}
    (directory / "config.json").write_text(json.dumps(config))
    (directory / "model_card.json").write_text(json.dumps({**card, **(card_change or {})}))
    return directory


@pytest.mark.parametrize("config, card, message", [
    ([], None, "config.json: expected a JSON object, got list"),
    ({"d_model": "abc"}, None, "config.json: d_model: expected a whole number from 1 to 8192, got 'abc'"),
    ({"num_heads": 0}, None, "config.json: num_heads: expected a whole number"),
    ({"d_model": 200000, "d_ff": 200000}, None, "config.json: d_model: expected a whole number"),
    ({"d_model": 8192, "d_ff": 65536, "num_layers": 128}, None, "billion weights"),
    ({"layer_norm_epsilon": float("nan")}, None, "layer_norm_epsilon: expected a number > 0"),
    ({"dense_act_fn": "nonsense"}, None, "config.json: not a usable T5 config"),
    ({"d_model": 128}, None, "model.safetensors: weights do not fit config.json (decoder.block.0"),
    ({"vocab_size": 1000}, None, "weights do not fit config.json (shared.weight has shape [2000, 256]"),
    (None, {"length_penalty": "abc"}, "model_card.json: length_penalty must be a number"),
])
def test_bad_model_configs_are_one_line_errors_before_building(tmp_path, config, card, message):
    import time

    from dialog_agent.nlu.loading import load_nlu

    directory = _embedded_copy(tmp_path, config, card)
    start = time.perf_counter()
    with pytest.raises(CheckpointError) as caught:
        load_nlu(directory)
    assert time.perf_counter() - start < 10  # never builds the model it describes
    text = str(caught.value)
    assert message in text and "\n" not in text, text
