"""The run-time engine of the MiniLM NLU (ONNX Runtime graphs, numpy arrays, no torch)
computes what the torch modules compute: the decoder's weights layout, its memory and every
decoding step of the pointer decoder (against the torch decoder that is trained,
teacher-forced), to 1e-5. The encoder is checked against BertModel in test_nlu_minilm.py."""
from __future__ import annotations

import numpy as np
import pytest
import torch

from dialog_agent.nlu.minilm import ops
from dialog_agent.nlu.minilm.pointer import PointerConfig, PointerDecoder
from dialog_agent.nlu.minilm.pointer_config import decoder_shapes


def test_the_key_mask_is_an_additive_bias():
    bias = ops.key_bias(np.array([[True, False, True]]))
    assert bias.shape == (1, 1, 1, 3) and bias.dtype == np.float32
    assert bias[0, 0, 0, 0] == 0 and bias[0, 0, 0, 1] == -np.inf


@pytest.mark.parametrize("adapter_layers, decoder_layers", [(0, 1), (1, 2), (2, 3)])
def test_the_weights_layout_is_the_torch_decoders(adapter_layers, decoder_layers):
    """The loader checks a weights file against `decoder_shapes` without building a decoder:
    those are exactly the names and shapes of the trained module."""
    config = PointerConfig(feature_width=48, verbs=["open", "take", "wash"], d_model=16, heads=2, d_ff=24,
                           adapter_layers=adapter_layers, decoder_layers=decoder_layers, max_length=6)
    with torch.device("meta"):
        module = {name: tuple(value.shape) for name, value in PointerDecoder(config).state_dict().items()}
    assert decoder_shapes(config) == module


def _teacher_forced(decoder: PointerDecoder, features, mask, copyable, tokens) -> np.ndarray:
    with torch.no_grad():
        logits = decoder(torch.from_numpy(features), torch.from_numpy(mask), torch.from_numpy(copyable),
                         torch.from_numpy(tokens))
    return torch.log_softmax(logits, dim=-1).numpy()


@pytest.mark.parametrize("beams", [1, 3])
def test_every_decoding_step_equals_the_torch_decoder(beams):
    """Incremental decoding (cached keys/values, the beams of a source sharing its memory)
    gives the log-probabilities of the torch decoder's full causal pass at every position."""
    torch.manual_seed(3)
    decoder = PointerDecoder(PointerConfig(feature_width=16, verbs=["open", "take"], d_model=32, heads=2, d_ff=64,
                                           dropout=0.0, adapter_layers=1, decoder_layers=2)).eval()
    runtime = decoder.runtime()
    rng = np.random.default_rng(1)
    features = rng.standard_normal((2, 7, 16)).astype(np.float32)
    mask = np.ones((2, 7), dtype=bool)
    mask[1, 5:] = False
    copyable = mask.copy()
    copyable[:, 0] = False
    fixed = decoder.config.fixed
    # per hypothesis (source b, beam j: row b * beams + j) its own output ids
    sequences = np.array([[0, 4 + (r % 2), fixed + 1 + r % 3, 2, fixed + 4, 1] for r in range(2 * beams)])
    expected = _teacher_forced(decoder, np.repeat(features, beams, 0), np.repeat(mask, beams, 0),
                               np.repeat(copyable, beams, 0), sequences)
    state, caches = runtime.encode(features, mask, copyable), [[] for _ in runtime.blocks]
    for position in range(sequences.shape[1]):
        got = runtime.step(sequences[:, position], position, state, caches, beams=beams)
        finite = np.isfinite(expected[:, position])
        assert np.array_equal(finite, np.isfinite(got))
        assert np.allclose(got[finite], expected[:, position][finite], atol=1e-5)
    assert runtime.parameter_count == sum(p.numel() for p in decoder.parameters())


def test_threads_reach_the_sessions_and_torch_once_loaded(tmp_path):
    from dialog_agent.nlu.minilm.onnx_graph import session
    from dialog_agent.nlu.threads import chosen_threads, set_threads

    before = torch.get_num_threads()
    try:
        set_threads(1)
        assert chosen_threads() == 1
        assert torch.get_num_threads() == 1  # torch is loaded here: it follows
        runtime = PointerDecoder(PointerConfig(feature_width=8, verbs=["open"], d_model=16, heads=2, d_ff=16)).runtime()
        from dialog_agent.nlu.minilm.pointer_graph import step_model

        assert session(step_model(runtime)).get_session_options().intra_op_num_threads == 1
    finally:
        torch.set_num_threads(before)
