"""The pointer decoder at run time, without torch: its memory over the encoder features
once per request, then one step per output token for all beam hypotheses of a batch at
once, both run by ONNX Runtime (`pointer_graph.py`); numpy holds the weights and does the
embedding lookups and masks.

The same arithmetic as `pointer.PointerDecoder` (torch, used to train it) in eval mode:
`tests/test_nlu_engine.py` checks each step's log-probabilities against the torch decoder's
teacher-forced ones to 1e-5. What differs is the bookkeeping, chosen for a few rows per
step: the memory is kept once per source (not copied per beam), the beams of a source
attend to it in one matrix product, and the self-attention keys and values of all earlier
positions are one array per block that the search reorders once per step.
"""
from __future__ import annotations

import math

import numpy as np

from dialog_agent.nlu.minilm.ops import FLOAT, key_bias
from dialog_agent.nlu.minilm.pointer_config import PointerConfig, decoder_shapes

_LINEARS = ("qkv", "out", "cross_q", "cross_kv", "cross_out", "ff1", "ff2")
_NORMS = ("norm1", "norm2", "norm3")


def _linear(state: dict[str, np.ndarray], name: str) -> tuple[np.ndarray, np.ndarray]:
    """A Linear's weight as a contiguous (in, out) matrix, and its bias: `x @ W + b`."""
    return np.ascontiguousarray(state[name + ".weight"].T), state[name + ".bias"]


def _block(state: dict[str, np.ndarray], p: str) -> dict:
    names = [n for n in _LINEARS if p + n + ".weight" in state]
    block = {n: _linear(state, p + n) for n in names}
    block.update({n: (state[p + n + ".weight"], state[p + n + ".bias"]) for n in _NORMS if p + n + ".weight" in state})
    return block


class PointerRuntime:
    """The decoder's weights (float32) and its inference passes (see module doc)."""

    def __init__(self, config: PointerConfig, state: dict[str, np.ndarray]) -> None:
        """`state`: every tensor of `pointer_config.decoder_shapes(config)` (float arrays)."""
        self.config = config
        self.parameter_count = sum(int(np.asarray(state[name]).size) for name in decoder_shapes(config))
        state = {name: np.asarray(state[name], dtype=FLOAT) for name in decoder_shapes(config)}
        self.heads = config.heads
        self.eps = 1e-5  # nn.LayerNorm's default, which every norm of the decoder uses
        self.in_proj = _linear(state, "in_proj")
        self.in_norm = (state["in_norm.weight"], state["in_norm.bias"])
        self.adapter = [_block(state, f"adapter.{i}.") for i in range(config.adapter_layers)]
        self.memory_norm = (state["memory_norm.weight"], state["memory_norm.bias"])
        self.fixed_embed = state["fixed_embed.weight"]
        self.copy_embed = _linear(state, "copy_embed")
        self.positions = state["positions.weight"]
        self.blocks = [_block(state, f"blocks.{i}.") for i in range(config.decoder_layers)]
        self.final_norm = (state["final_norm.weight"], state["final_norm.bias"])
        self.fixed_head = _linear(state, "fixed_head")
        self.pointer_q = _linear(state, "pointer_q")
        self.pointer_k = _linear(state, "pointer_k")
        self._sessions: dict[str, object] = {}
        self._outputs = ["logp"] + [f"cache_out{i}" for i in range(config.decoder_layers)]

    def encode(self, features: np.ndarray, mask: np.ndarray, copyable: np.ndarray | None = None) -> dict:
        """features (N, L, width), mask (N, L) bool (True = a piece) -> the decoder's memory, once
        per source. `copyable` (N, L) bool marks the pieces a copy may point at (default: `mask`)."""
        n, length, _ = features.shape
        d, heads = self.config.d_model, self.heads
        bias = key_bias(mask)
        feeds = {"features": np.asarray(features, dtype=FLOAT), "bias": bias,
                 "heads_shape": np.array([n, length, heads, d // heads], np.int64),
                 "flat_shape": np.array([n, length, d], np.int64)}
        names = ["copy", "keys"] + [f"m{kind}{i}" for i in range(len(self.blocks)) for kind in "kv"]
        state = dict(zip(names, self._session("memory").run(names, feeds)))
        state["bias"] = bias
        state["pointer_bias"] = key_bias(mask if copyable is None else copyable)[:, 0]
        return state

    def _embed(self, tokens: np.ndarray, position: int, state: dict, beams: int) -> np.ndarray:
        """(N * beams,) output ids -> (N * beams, d): a fixed id's embedding or the copied
        piece's projection, plus the position's."""
        fixed = self.config.fixed
        sources = np.arange(tokens.shape[0]) // beams
        copied = state["copy"][sources, np.maximum(tokens - fixed, 0)]
        x = np.where((tokens >= fixed)[:, None], copied, self.fixed_embed[np.minimum(tokens, fixed - 1)])
        return x + self.positions[position]

    def step(self, tokens: np.ndarray, position: int, state: dict, caches: list[list], beams: int = 1) -> np.ndarray:
        """Log-probabilities (N * beams, fixed + L) of the token after `tokens` (N * beams,),
        the hypotheses of source b being rows b * beams ... b * beams + beams - 1. `caches`
        (one list per block) hold the keys and values of the earlier positions, replaced by
        the grown ones."""
        rows, d = tokens.shape[0], self.config.d_model
        sources, length = state["bias"].shape[0], state["bias"].shape[-1]
        heads = self.heads
        feeds = {"x": self._embed(tokens, position, state, beams), "bias": state["bias"], "keys": state["keys"],
                 "pointer_bias": state["pointer_bias"], "rows_shape": np.array([rows, d], np.int64),
                 "beam_shape": np.array([sources, beams, heads, d // heads], np.int64),
                 "query_shape": np.array([sources, beams, d], np.int64),
                 "logits_shape": np.array([rows, length], np.int64)}
        for i, cache in enumerate(caches):
            feeds[f"cache{i}"] = cache[0] if cache else np.zeros((rows, 2, heads, 0, d // heads), FLOAT)
            feeds[f"mk{i}"], feeds[f"mv{i}"] = state[f"mk{i}"], state[f"mv{i}"]
        logp, *grown = self._session("step").run(self._outputs, feeds)
        for cache, keys in zip(caches, grown):
            cache[:] = [keys]
        return logp

    def _session(self, which: str = "step"):
        """The ONNX Runtime session of the memory or of a step, made at first use (it packs
        the weights)."""
        if which not in self._sessions:
            from dialog_agent.nlu.minilm import pointer_graph
            from dialog_agent.nlu.minilm.onnx_graph import session

            build = pointer_graph.memory_model if which == "memory" else pointer_graph.step_model
            self._sessions[which] = session(build(self))
        return self._sessions[which]
