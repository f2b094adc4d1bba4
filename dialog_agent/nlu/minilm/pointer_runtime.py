"""The pointer decoder at run time, in numpy: its memory over the encoder features, then one
step per output token for all beam hypotheses of a batch at once.

The same arithmetic as `pointer.PointerDecoder` (torch, used to train it) in eval mode:
`tests/test_nlu_numpy.py` checks each step's log-probabilities against the torch decoder's
teacher-forced ones to 1e-5. What differs is the bookkeeping, chosen for a few rows per
step: the memory is kept once per source (not copied per beam), the beams of a source
attend to it in one matrix product, and the self-attention keys and values of all earlier
positions are one array per block that the search reorders once per step.
"""
from __future__ import annotations

import math

import numpy as np

from dialog_agent.nlu.minilm.ops import FLOAT, attention, gelu, key_bias, layer_norm, log_softmax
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

    def _split(self, x: np.ndarray) -> np.ndarray:
        """(N, L, d) -> (N, heads, L, d / heads)."""
        n, length, d = x.shape
        return x.reshape(n, length, self.heads, d // self.heads).transpose(0, 2, 1, 3)

    def encode(self, features: np.ndarray, mask: np.ndarray, copyable: np.ndarray | None = None) -> dict:
        """features (N, L, width), mask (N, L) bool (True = a piece) -> the decoder's memory, once
        per source. `copyable` (N, L) bool marks the pieces a copy may point at (default: `mask`)."""
        n, length, _ = features.shape
        d = self.config.d_model
        x = layer_norm(np.asarray(features, dtype=FLOAT) @ self.in_proj[0] + self.in_proj[1], *self.in_norm, self.eps)
        bias = key_bias(mask)
        for w in self.adapter:
            h = layer_norm(x, *w["norm1"], self.eps)
            q, k, v = np.split(h @ w["qkv"][0] + w["qkv"][1], 3, axis=-1)
            attn = attention(self._split(q), self._split(k), self._split(v), bias)
            x = x + (attn.transpose(0, 2, 1, 3).reshape(n, length, d) @ w["out"][0] + w["out"][1])
            h = layer_norm(x, *w["norm3"], self.eps)
            x = x + (gelu(h @ w["ff1"][0] + w["ff1"][1]) @ w["ff2"][0] + w["ff2"][1])
        memory = layer_norm(x, *self.memory_norm, self.eps)
        kv = []
        for w in self.blocks:
            k, v = np.split(memory @ w["cross_kv"][0] + w["cross_kv"][1], 2, axis=-1)
            kv.append((self._split(k), self._split(v)))
        pointer_keys = memory @ self.pointer_k[0] + self.pointer_k[1]
        return {"kv": kv, "bias": bias, "copy": memory @ self.copy_embed[0] + self.copy_embed[1],
                "keys": pointer_keys.transpose(0, 2, 1) * FLOAT(1.0 / math.sqrt(d)),
                "pointer_bias": key_bias(mask if copyable is None else copyable)[:, 0]}

    def _embed(self, tokens: np.ndarray, position: int, state: dict, beams: int) -> np.ndarray:
        """(N * beams,) output ids -> (N * beams, d): a fixed id's embedding or the copied
        piece's projection, plus the position's."""
        fixed = self.config.fixed
        sources = np.arange(tokens.shape[0]) // beams
        copied = state["copy"][sources, np.maximum(tokens - fixed, 0)]
        x = np.where((tokens >= fixed)[:, None], copied, self.fixed_embed[np.minimum(tokens, fixed - 1)])
        return x + self.positions[position]

    def _block_step(self, w: dict, x: np.ndarray, kv: tuple, bias: np.ndarray, cache: list, beams: int) -> np.ndarray:
        """One decoder block for one position of every hypothesis; `cache` holds the (rows, 2,
        heads, positions, dk) keys and values of the earlier positions, extended in place."""
        rows, d = x.shape
        heads, dk = self.heads, d // self.heads
        h = layer_norm(x, *w["norm1"], self.eps)
        qkv = (h @ w["qkv"][0] + w["qkv"][1]).reshape(rows, 3, heads, 1, dk)
        keys = np.concatenate([cache[0], qkv[:, 1:]], axis=3) if cache else qkv[:, 1:]
        cache[:] = [keys]
        attn = attention(qkv[:, 0], keys[:, 0], keys[:, 1]).reshape(rows, d)
        x = x + (attn @ w["out"][0] + w["out"][1])
        h = layer_norm(x, *w["norm2"], self.eps)
        # the beams of a source as the query rows of one attention over its memory
        q = (h @ w["cross_q"][0] + w["cross_q"][1]).reshape(rows // beams, beams, heads, dk).transpose(0, 2, 1, 3)
        attn = attention(q, kv[0], kv[1], bias).transpose(0, 2, 1, 3).reshape(rows, d)
        x = x + (attn @ w["cross_out"][0] + w["cross_out"][1])
        h = layer_norm(x, *w["norm3"], self.eps)
        return x + (gelu(h @ w["ff1"][0] + w["ff1"][1]) @ w["ff2"][0] + w["ff2"][1])

    def step(self, tokens: np.ndarray, position: int, state: dict, caches: list[list], beams: int = 1) -> np.ndarray:
        """Log-probabilities (N * beams, fixed + L) of the token after `tokens` (N * beams,),
        the hypotheses of source b being rows b * beams ... b * beams + beams - 1."""
        x = self._embed(tokens, position, state, beams)
        for w, kv, cache in zip(self.blocks, state["kv"], caches):
            x = self._block_step(w, x, kv, state["bias"], cache, beams)
        h = layer_norm(x, *self.final_norm, self.eps)
        fixed = h @ self.fixed_head[0] + self.fixed_head[1]
        query = (h @ self.pointer_q[0] + self.pointer_q[1]).reshape(-1, beams, h.shape[-1])
        pointer = (np.matmul(query, state["keys"]) + state["pointer_bias"]).reshape(h.shape[0], -1)
        return log_softmax(np.concatenate([fixed, pointer], axis=-1))
