"""The encoder's int8 path: close to the exact fp32 one, chosen by card or flag, refused clearly."""
from __future__ import annotations

import importlib.util
import json
import shutil

import pytest
import torch

from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.loading import load_nlu
from dialog_agent.nlu.minilm import encoder as minilm
from dialog_agent.nlu.minilm.dense import Dense
from dialog_agent.nlu.minilm.encoder import EncoderFiles, MiniLmEncoder, file_sha256
from dialog_agent.nlu.minilm.files import encoder_precision
from dialog_agent.nlu.precision import DEFAULT_ENCODER_PRECISION, PrecisionError, check_precision
from dialog_agent.paths import EMBEDDED_MINILM_NLU_DIR
from tests.minilm_tiny import write_tiny_encoder


@pytest.fixture(scope="module")
def tiny_files(tmp_path_factory) -> EncoderFiles:
    directory = write_tiny_encoder(tmp_path_factory.mktemp("encoder"))
    return EncoderFiles(directory, file_sha256(directory / "model.safetensors"))


def test_int8_dense_is_the_fp32_product_within_quantisation_error():
    torch.manual_seed(0)
    weight, bias = torch.randn(64, 96) * 0.05, torch.randn(96) * 0.1
    x, residual = torch.randn(2, 7, 64), torch.randn(2, 7, 96)
    exact, quantized = Dense(weight, bias, "fp32"), Dense(weight, bias, "int8")
    assert torch.equal(exact(x), torch.matmul(x, weight) + bias)  # fp32: the same bits as before
    assert torch.equal(exact(x, residual), residual + torch.matmul(x, weight) + bias)
    error = (quantized(x) - exact(x)).abs().max() / exact(x).abs().max()
    assert 0 < error < 0.02
    assert torch.allclose(quantized(x, residual), residual + quantized(x))


def test_int8_encoder_features_stay_close_to_the_exact_ones(tiny_files):
    exact = MiniLmEncoder.from_files(tiny_files, layers=(1, 2))
    quantized = MiniLmEncoder.from_files(tiny_files, layers=(1, 2), precision="int8")
    assert (exact.bert.precision, quantized.bert.precision) == ("fp32", "int8")
    encoded = exact.tokenize([True, False], ["bring me this cup", "open the fridge please"])
    mask = encoded.attention_mask.bool()
    a, b = exact.features(encoded)[mask], quantized.features(encoded)[mask]
    assert not torch.equal(a, b)
    assert torch.nn.functional.cosine_similarity(a, b, dim=-1).min() > 0.99


def test_an_int8_request_reads_the_same_numbers_alone_or_in_a_batch(tiny_files):
    """Serving batches requests of different users: one's result must not depend on another's."""
    quantized = MiniLmEncoder.from_files(tiny_files, layers=(1, 2), precision="int8")
    utterances = ["bring me this cup", "open the fridge please, it is the big white one over there"]
    batch = quantized.tokenize([True, False], utterances)
    together = quantized.features(batch)
    for row, (flag, utterance) in enumerate(zip([True, False], utterances)):
        alone = quantized.features(quantized.tokenize([flag], [utterance]))
        assert torch.equal(together[row, : alone.shape[1]], alone[0])
        assert not together[row, alone.shape[1]:].any()  # padding: zeros, masked downstream


def test_precision_comes_from_the_caller_then_the_card_then_the_default():
    assert encoder_precision({}) == DEFAULT_ENCODER_PRECISION
    assert encoder_precision({"encoder_precision": "fp32"}) == "fp32"
    assert encoder_precision({"encoder_precision": "fp32"}, "int8") == "int8"
    with pytest.raises(CheckpointError, match="encoder precision must be one of fp32, int8, not 'fp16'"):
        encoder_precision({"encoder_precision": "fp16"})
    with pytest.raises(PrecisionError):
        check_precision(8)


def test_a_torch_without_int8_kernels_defaults_to_fp32_and_refuses_int8(monkeypatch):
    from dialog_agent.nlu.minilm import dense

    monkeypatch.setattr(dense, "int8_available", lambda: False)
    assert encoder_precision({}) == "fp32"
    with pytest.raises(CheckpointError, match="int8 needs torch's quantized CPU kernels"):
        encoder_precision({}, "int8")
    with pytest.raises(PrecisionError, match="int8 needs"):
        Dense(torch.zeros(4, 4), torch.zeros(4), "int8")


def test_a_t5_model_refuses_an_encoder_precision():
    with pytest.raises(CheckpointError, match="a T5 model has no encoder precision"):
        load_nlu("scratch", encoder_precision="int8")


@pytest.mark.skipif(importlib.util.find_spec(minilm.PACKAGE) is None, reason="MiniLM wheel not installed")
def test_card_precision_and_flag_pick_the_shipped_encoder_arithmetic(tmp_path):
    for name in ("config.json", "decoder.safetensors", "model_card.json"):
        shutil.copy(EMBEDDED_MINILM_NLU_DIR / name, tmp_path / name)
    card = json.loads((tmp_path / "model_card.json").read_text(encoding="utf-8"))
    (tmp_path / "model_card.json").write_text(json.dumps({**card, "encoder_precision": "fp32"}))
    assert load_nlu(tmp_path).encoder.bert.precision == "fp32"
    nlu = load_nlu(tmp_path, encoder_precision="int8")
    assert nlu.encoder.bert.precision == "int8"
    assert nlu.predict(["yes | cup, plate | bring me that cup", "no |  | put the milk in the fridge"]) == \
        ["carry #cup", "insert milk, fridge"]


def test_predict_flag_refuses_an_unknown_precision(capsys):
    from cli.main import main

    with pytest.raises(SystemExit):
        main(["predict", "--encoder-precision", "fp16"])
    assert "invalid choice: 'fp16'" in capsys.readouterr().err
