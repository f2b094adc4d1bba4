"""The numpy engine of the MiniLM NLU computes what the torch modules it replaced compute:
each op, the decoder's weights layout, and every decoding step of the pointer decoder
(against the torch decoder that is trained, teacher-forced), to 1e-5."""
from __future__ import annotations

import math

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from dialog_agent.nlu.minilm import ops
from dialog_agent.nlu.minilm.pointer import PointerConfig, PointerDecoder
from dialog_agent.nlu.minilm.pointer_config import decoder_shapes


def test_each_op_equals_the_torch_op():
    rng = np.random.default_rng(0)
    x = (rng.standard_normal((3, 5, 24)) * 3).astype(np.float32)
    t = torch.from_numpy(x)
    grid = np.linspace(-12, 12, 20001, dtype=np.float32)
    assert np.abs(ops.erf(grid) - np.array([math.erf(float(value)) for value in grid])).max() < 5e-7
    assert np.allclose(ops.gelu(x), F.gelu(t).numpy(), atol=1e-6)
    weight, bias = rng.standard_normal(24).astype(np.float32), rng.standard_normal(24).astype(np.float32)
    assert np.allclose(ops.layer_norm(x, weight, bias, 1e-12),
                       F.layer_norm(t, (24,), torch.from_numpy(weight), torch.from_numpy(bias), 1e-12).numpy(), atol=1e-5)
    masked = x.copy()
    masked[0, 0, 3:] = -np.inf
    assert np.array_equal(np.isinf(ops.log_softmax(masked)), np.isinf(masked))
    finite = np.isfinite(masked)
    assert np.allclose(ops.log_softmax(masked)[finite], torch.log_softmax(torch.from_numpy(masked), -1).numpy()[finite],
                       atol=1e-5)
    q, k, v = (rng.standard_normal((2, 3, 4, 8)).astype(np.float32) for _ in range(3))
    mask = np.array([[True, True, True, False], [True, True, False, False]])
    got = ops.attention(q, k, v, ops.key_bias(mask))
    expected = F.scaled_dot_product_attention(*(torch.from_numpy(a) for a in (q, k, v)),
                                              attn_mask=torch.from_numpy(ops.key_bias(mask)))
    assert np.allclose(got, expected.numpy(), atol=1e-5)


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
    """Incremental numpy decoding (cached keys/values, the beams of a source sharing its memory)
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


def test_threads_are_set_without_torch_and_reach_torch_once_loaded():
    from threadpoolctl import threadpool_info

    from dialog_agent.nlu.threads import set_threads

    before = torch.get_num_threads()
    try:
        set_threads(1)
        blas = [pool for pool in threadpool_info() if pool["user_api"] == "blas"]
        assert blas and all(pool["num_threads"] == 1 for pool in blas)
        assert torch.get_num_threads() == 1  # torch is loaded here: it follows
    finally:
        torch.set_num_threads(before)
