"""BERT's forward pass (post-norm, exact GELU) in numpy, built straight from a safetensors
state dict and the model's `config.json`.

The frozen encoder needs only the arithmetic, not `transformers` or torch (whose imports
alone cost seconds and hundreds of MB at every start of `predict`, `chat` or `test`), and
at one short sentence per request a tensor library spends much of its time on per-call
bookkeeping. `tests/test_nlu_minilm.py` checks this against `transformers.BertModel`'s
hidden states (1e-5), on a tiny random BERT and on the real weights.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dialog_agent.nlu.minilm.ops import FLOAT, attention, gelu, key_bias, layer_norm


class BertWeightsError(ValueError):
    """A config or state dict that is not the BERT variant this forward pass computes."""


@dataclass(frozen=True)
class BertShape:
    """What `config.json` says about the tensors (the fields a BERT forward pass needs)."""

    layers: int
    hidden: int
    heads: int
    intermediate: int
    vocab: int
    positions: int
    types: int
    eps: float

    @classmethod
    def from_config(cls, raw: dict) -> "BertShape":
        """Raises BertWeightsError for another model type or an unsupported variant."""
        if raw.get("model_type") != "bert":
            raise BertWeightsError(f"model_type is {raw.get('model_type')!r}, expected 'bert'")
        act, positions = raw.get("hidden_act", "gelu"), raw.get("position_embedding_type", "absolute")
        if act != "gelu" or positions != "absolute":
            raise BertWeightsError(f"unsupported BERT variant (act {act!r}, position embeddings {positions!r})")
        try:
            shape = cls(layers=int(raw["num_hidden_layers"]), hidden=int(raw["hidden_size"]),
                        heads=int(raw["num_attention_heads"]), intermediate=int(raw["intermediate_size"]),
                        vocab=int(raw["vocab_size"]), positions=int(raw["max_position_embeddings"]),
                        types=int(raw.get("type_vocab_size", 2)), eps=float(raw.get("layer_norm_eps", 1e-12)))
        except (KeyError, TypeError, ValueError) as error:
            raise BertWeightsError(f"config lacks a usable {error}") from None
        if min(shape.layers, shape.hidden, shape.heads, shape.intermediate) < 1 or shape.hidden % shape.heads:
            raise BertWeightsError("config: layers, sizes and heads must be positive, hidden a multiple of heads")
        return shape

    def expected(self) -> dict[str, tuple[int, ...]]:
        """Every weight name (without a `bert.` prefix) and its shape."""
        d, ff = self.hidden, self.intermediate
        names = {"embeddings.word_embeddings.weight": (self.vocab, d),
                 "embeddings.position_embeddings.weight": (self.positions, d),
                 "embeddings.token_type_embeddings.weight": (self.types, d),
                 "embeddings.LayerNorm.weight": (d,), "embeddings.LayerNorm.bias": (d,)}
        for i in range(self.layers):
            p = f"encoder.layer.{i}."
            for linear, shape in (("attention.self.query", (d, d)), ("attention.self.key", (d, d)),
                                  ("attention.self.value", (d, d)), ("attention.output.dense", (d, d)),
                                  ("intermediate.dense", (ff, d)), ("output.dense", (d, ff))):
                names[p + linear + ".weight"], names[p + linear + ".bias"] = shape, shape[:1]
            for norm in ("attention.output.LayerNorm", "output.LayerNorm"):
                names[p + norm + ".weight"], names[p + norm + ".bias"] = (d,), (d,)
        return names


def checked_state(state: dict[str, np.ndarray], shape: BertShape) -> dict[str, np.ndarray]:
    """The float32 weights of `state`, named without the `bert.` prefix some copies keep, each
    present with its expected shape (BertWeightsError otherwise). The pooler and the
    `position_ids` buffer some transformers versions save are not weights: dropped."""
    state = {key.removeprefix("bert."): value for key, value in state.items()}
    expected = shape.expected()
    missing = [key for key in expected if key not in state]
    unexpected = [key for key in state if key not in expected and not key.startswith("pooler.")
                  and not key.endswith("position_ids")]
    if missing or unexpected:
        raise BertWeightsError(f"weights do not fit the config ({'missing' if missing else 'unexpected'} "
                               f"{(missing or unexpected)[:3]})")
    for key, size in expected.items():
        if tuple(state[key].shape) != size:
            raise BertWeightsError(f"weights do not fit the config ({key}: {tuple(state[key].shape)}, expected {size})")
        if not np.issubdtype(state[key].dtype, np.floating):
            raise BertWeightsError(f"weights do not fit the config ({key}: {state[key].dtype}, expected floats)")
    return {key: np.asarray(state[key], dtype=FLOAT) for key in expected}


class NumpyBert:
    """The forward pass on transposed (in, out) weights, query/key/value fused (see module doc)."""

    def __init__(self, state: dict[str, np.ndarray], shape: BertShape) -> None:
        """`state` as `checked_state` returns it."""
        self.parameter_count = sum(int(value.size) for value in state.values())

        def linear(name: str) -> tuple[np.ndarray, np.ndarray]:
            return np.ascontiguousarray(state[name + ".weight"].T), state[name + ".bias"]

        def norm(name: str) -> tuple[np.ndarray, np.ndarray]:
            return state[name + ".weight"], state[name + ".bias"]

        self.shape = shape
        self.heads, self.eps = shape.heads, shape.eps
        self.words = state["embeddings.word_embeddings.weight"]
        self.positions = state["embeddings.position_embeddings.weight"]
        self.types = state["embeddings.token_type_embeddings.weight"]
        self.embed_norm = norm("embeddings.LayerNorm")
        self.layers = []
        for i in range(shape.layers):
            p = f"encoder.layer.{i}."
            names = [p + f"attention.self.{name}" for name in ("query", "key", "value")]
            qkv = (np.ascontiguousarray(np.concatenate([state[n + ".weight"] for n in names]).T),
                   np.concatenate([state[n + ".bias"] for n in names]))
            self.layers.append({
                "qkv": qkv, "out": linear(p + "attention.output.dense"),
                "norm1": norm(p + "attention.output.LayerNorm"),
                "ff1": linear(p + "intermediate.dense"), "ff2": linear(p + "output.dense"),
                "norm2": norm(p + "output.LayerNorm"),
            })

    def __call__(self, input_ids: np.ndarray, attention_mask: np.ndarray, token_type_ids: np.ndarray,
                 depth: int | None = None) -> list[np.ndarray]:
        """Hidden states [embeddings, layer 1, ..., layer `depth`] (default: all layers), each
        (N, L, d) float32: a model that reads only lower layers does not pay for the upper ones."""
        n, length = input_ids.shape
        x = self.words[input_ids] + self.positions[:length][None] + self.types[token_type_ids]
        d = x.shape[-1]
        x = layer_norm(x, *self.embed_norm, self.eps).reshape(n * length, d)
        bias = key_bias(np.asarray(attention_mask) != 0)
        hidden = [x.reshape(n, length, d)]
        heads, dk = self.heads, d // self.heads
        for w in self.layers[:depth]:
            qkv = (x @ w["qkv"][0] + w["qkv"][1]).reshape(n, length, 3, heads, dk).transpose(2, 0, 3, 1, 4)
            attn = attention(qkv[0], qkv[1], qkv[2], bias).transpose(0, 2, 1, 3).reshape(n * length, d)
            x = layer_norm(x + (attn @ w["out"][0] + w["out"][1]), *w["norm1"], self.eps)
            h = gelu(x @ w["ff1"][0] + w["ff1"][1])
            x = layer_norm(x + (h @ w["ff2"][0] + w["ff2"][1]), *w["norm2"], self.eps)
            hidden.append(x.reshape(n, length, d))
        return hidden
