"""A hostile or damaged MiniLM model directory (`--model DIR`) is one line, never a traceback,
an endless read, or a silently wrong model."""
from __future__ import annotations

import json
import os

import pytest
import torch

from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.minilm.encoder import EncoderFiles, MiniLmEncoder, file_sha256
from dialog_agent.nlu.minilm.files import load_decoder, load_minilm_nlu, save_model
from dialog_agent.nlu.minilm.pointer import PointerConfig, PointerDecoder
from tests.minilm_tiny import write_tiny_encoder


@pytest.fixture(scope="module")
def tiny_encoder(tmp_path_factory) -> MiniLmEncoder:
    directory = write_tiny_encoder(tmp_path_factory.mktemp("encoder"))
    return MiniLmEncoder.from_files(EncoderFiles(directory, file_sha256(directory / "model.safetensors")))


@pytest.fixture
def model_dir(tmp_path):
    torch.manual_seed(0)
    decoder = PointerDecoder(PointerConfig(feature_width=32, verbs=["carry", "open", "wash"], d_model=32, heads=2,
                                           d_ff=64, decoder_layers=1, max_length=8))
    save_model(decoder, {"encoder_layers": [-1], "length_penalty": 1.0}, tmp_path / "m")
    return tmp_path / "m"


def _edit(path, **changes):
    data = json.loads(path.read_text(encoding="utf-8"))
    data.update(changes)
    path.write_text(json.dumps(data), encoding="utf-8")


def _one_line_error(model_dir, encoder=None) -> str:
    with pytest.raises(CheckpointError) as caught:
        if encoder is None:
            load_decoder(model_dir)
        else:
            load_minilm_nlu(model_dir, encoder=encoder)
    message = str(caught.value)
    assert "\n" not in message and len(message) < 400
    return message


def test_a_saved_directory_loads_and_its_card_records_the_decoder_sha256(model_dir, tiny_encoder):
    card = json.loads((model_dir / "model_card.json").read_text(encoding="utf-8"))
    assert card["decoder"]["weights_sha256"] == file_sha256(model_dir / "decoder.safetensors")
    nlu = load_minilm_nlu(model_dir, encoder=tiny_encoder)
    assert nlu.decoder.config.verbs == ["carry", "open", "wash"]


@pytest.mark.parametrize("field, value, expected", [
    ("heads", 3, "heads: expected a divisor of d_model 32, got 3"),
    ("d_model", "32", "d_model: expected a whole number from 1 to 4096, got '32'"),
    ("d_model", -32, "d_model: expected a whole number from 1 to 4096, got -32"),
    ("feature_width", 0, "feature_width: expected a whole number from 1 to 16384"),
    ("decoder_layers", 100000, "decoder_layers: expected a whole number from 1 to 24"),
    ("adapter_layers", -1, "adapter_layers: expected a whole number from 0 to 24"),
    ("max_length", True, "max_length: expected a whole number from 2 to 64"),
    ("dropout", 2.5, "dropout: expected a number from 0 to 1"),
    ("verbs", "carry", "verbs: expected a list of 1 to 1000 distinct verbs"),
    ("verbs", [], "verbs: expected a list of 1 to 1000 distinct verbs"),
    ("verbs", ["carry"] * 97, "verbs: expected distinct verbs, 'carry' is listed twice"),
    ("verbs", ["carry", 7, "wash"], "verbs"),
    ("verbs", ["carry", "Open Door", "wash"], "verbs: expected verbs of lower-case letters"),
    ("colour", "red", "colour: unknown field"),
])
def test_every_config_field_is_checked_against_its_schema(model_dir, field, value, expected):
    _edit(model_dir / "config.json", **{field: value})
    assert expected in _one_line_error(model_dir)


@pytest.mark.parametrize("field, value, expected", [
    ("encoder_layers", [], "encoder_layers: expected a non-empty list"),
    ("encoder_layers", 3, "encoder_layers: expected a non-empty list"),
    ("encoder_layers", [99], "encoder_layers: expected layer indices from -48 to 47, got 99"),
    ("encoder_layers", [1, 1], "encoder_layers: expected distinct layer indices"),
    ("encoder_layers", ["1"], "encoder_layers"),
    ("length_penalty", "1", "length_penalty: expected a number from -10 to 10"),
    ("length_penalty", 1e308, "length_penalty: expected a number from -10 to 10"),
    ("fit_margin", -1, "fit_margin: expected a number >= 0, or null"),
    ("mend_phrases", "no", "mend_phrases: expected true or false"),
    ("kind", "dialog-agent-minilm-nlu2", None),
    ("decoder", {"weights_sha256": "abc"}, "decoder.weights_sha256: expected the hex sha256"),
])
def test_every_card_field_is_checked_against_its_schema(model_dir, field, value, expected):
    _edit(model_dir / "model_card.json", **{field: value})
    message = _one_line_error(model_dir)
    assert expected is None or expected in message


def test_a_length_penalty_that_is_not_finite_is_refused(model_dir):
    path = model_dir / "model_card.json"
    path.write_text(path.read_text(encoding="utf-8").replace('"length_penalty": 1.0', '"length_penalty": NaN'))
    assert "length_penalty: expected a number from -10 to 10" in _one_line_error(model_dir)


def test_a_card_without_the_decoder_sha256_is_refused(model_dir):
    data = json.loads((model_dir / "model_card.json").read_text(encoding="utf-8"))
    del data["decoder"]
    (model_dir / "model_card.json").write_text(json.dumps(data), encoding="utf-8")
    assert "decoder: missing" in _one_line_error(model_dir)


def test_decoder_weights_with_their_tail_overwritten_are_refused(model_dir):
    path = model_dir / "decoder.safetensors"
    data = bytearray(path.read_bytes())
    data[-64:] = bytes(64)
    path.write_bytes(bytes(data))
    assert "is not the" in _one_line_error(model_dir) and "damaged" in _one_line_error(model_dir)


def test_weights_of_another_shape_are_refused_before_a_model_is_built(model_dir):
    """Card and weights agree (sha256 updated), but config.json says another shape."""
    _edit(model_dir / "config.json", d_ff=128)
    assert "weights do not fit config.json (adapter.0.ff1.weight" in _one_line_error(model_dir)


@pytest.mark.parametrize("name", ["model_card.json", "config.json", "decoder.safetensors"])
def test_a_link_to_an_endless_file_is_refused_without_reading_it(model_dir, name):
    (model_dir / name).unlink()
    (model_dir / name).symlink_to("/dev/zero")
    assert "not a regular file" in _one_line_error(model_dir)


def test_a_named_pipe_is_refused_without_waiting_for_a_writer(model_dir):
    (model_dir / "config.json").unlink()
    os.mkfifo(model_dir / "config.json")
    assert "not a regular file" in _one_line_error(model_dir)


def test_an_oversized_config_is_refused_by_size(model_dir):
    (model_dir / "config.json").write_text(" " * (2 << 20) + "{}", encoding="utf-8")
    assert "at most 1048576 are accepted" in _one_line_error(model_dir)


def test_encoder_layers_the_encoder_lacks_or_a_width_it_does_not_give_are_refused(model_dir, tiny_encoder):
    _edit(model_dir / "model_card.json", encoder_layers=[5])
    assert "the encoder has hidden states 0 to 2, got layer 5" in _one_line_error(model_dir, tiny_encoder)
    _edit(model_dir / "model_card.json", encoder_layers=[1, 2])
    assert "feature_width: expected 64 (2 encoder layers of width 32), got 32" in \
        _one_line_error(model_dir, tiny_encoder)


def test_predict_says_one_line_for_a_hostile_model_directory(model_dir, capsys):
    from cli.main import main

    _edit(model_dir / "config.json", heads=5)
    code = main(["predict", "--model", str(model_dir)])
    err = capsys.readouterr().err.strip()
    assert code != 0 and "Traceback" not in err and len(err.splitlines()) == 1
    assert "heads: expected a divisor of d_model 32, got 5" in err
