"""BERT's forward pass (post-norm, exact GELU) in plain tensor ops, built straight from a
safetensors state dict and the model's `config.json`.

The frozen encoder needs only the arithmetic, not `transformers` (whose import alone costs
seconds and hundreds of MB at every start of `predict`, `chat` or `test`), and at one short
sentence per request HF's forward spends much of its time on bookkeeping (mask building,
module calls, output objects). `tests/test_nlu_minilm.py` checks this against
`transformers.BertModel`'s hidden states.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F

from dialog_agent.nlu.minilm.dense import Dense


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


def checked_state(state: dict[str, torch.Tensor], shape: BertShape) -> dict[str, torch.Tensor]:
    """The fp32 weights of `state`, named without the `bert.` prefix some copies keep, each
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
    return {key: state[key].to(torch.float32) for key in expected}


class PlainBert:
    """The forward pass on transposed weights (see module doc)."""

    def __init__(self, state: dict[str, torch.Tensor], shape: BertShape, precision: str = "fp32") -> None:
        """`state` as `checked_state` returns it; `precision` (`precision.PRECISIONS`) of the
        linear layers that read a layer norm's output (query/key/value and the first
        feed-forward one, 58% of the weights): one scale per activation tensor fits those.
        The attention output and the GELU output (BERT's outlier activations) stay fp32: all
        four in int8 changed 1 of the 302 human-style requests, these two none (docs/nlu.md)."""
        self.parameter_count = sum(value.numel() for value in state.values())
        self.precision = precision

        def t(name: str, chosen: str = "fp32") -> Dense:
            return Dense(state[name + ".weight"].t().contiguous(), state[name + ".bias"], chosen)

        def norm(name: str) -> tuple[torch.Tensor, torch.Tensor]:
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
            q, k, v = (state[p + f"attention.self.{name}.weight"].t() for name in ("query", "key", "value"))
            bias = torch.cat([state[p + f"attention.self.{name}.bias"] for name in ("query", "key", "value")])
            self.layers.append({
                "qkv": Dense(torch.cat([q, k, v], dim=1).contiguous(), bias, precision),
                "out": t(p + "attention.output.dense"), "norm1": norm(p + "attention.output.LayerNorm"),
                "ff1": t(p + "intermediate.dense", precision), "ff2": t(p + "output.dense"),
                "norm2": norm(p + "output.LayerNorm"),
            })

    def __call__(self, input_ids, attention_mask, token_type_ids, depth: int | None = None) -> list:
        """Hidden states [embeddings, layer 1, ..., layer `depth`] (default: all layers), each
        (N, L, d): a model that reads only lower layers does not pay for the upper ones."""
        n, length = input_ids.shape
        if self.precision == "int8" and n > 1:
            return self._rows_alone(input_ids, attention_mask, token_type_ids, depth)
        x = self.words[input_ids] + self.positions[:length][None] + self.types[token_type_ids]
        d = x.shape[-1]
        x = F.layer_norm(x, (d,), *self.embed_norm, self.eps)
        bias = torch.zeros((n, 1, 1, length), dtype=x.dtype).masked_fill(attention_mask[:, None, None, :] == 0,
                                                                           torch.finfo(x.dtype).min)
        hidden = [x]
        dk = d // self.heads
        for w in self.layers[:depth]:
            qkv = w["qkv"](x)
            q, k, v = qkv.view(n, length, 3, self.heads, dk).permute(2, 0, 3, 1, 4).unbind(0)
            attn = F.scaled_dot_product_attention(q, k, v, attn_mask=bias).transpose(1, 2).reshape(n, length, d)
            x = F.layer_norm(w["out"](attn, x), (d,), *w["norm1"], self.eps)
            h = F.gelu(w["ff1"](x))
            x = F.layer_norm(w["ff2"](h, x), (d,), *w["norm2"], self.eps)
            hidden.append(x)
        return hidden

    def _rows_alone(self, input_ids, attention_mask, token_type_ids, depth: int | None) -> list:
        """int8 quantises each activation tensor with one scale, so a batch would make a row's
        numbers depend on the other rows (and their padding): each row runs alone on its own
        pieces, and the padding positions of the result are zeros (masked downstream)."""
        n, length = input_ids.shape
        hidden: list = []
        for row, size in enumerate(attention_mask.sum(dim=1).tolist()):
            alone = self(input_ids[row : row + 1, :size], attention_mask[row : row + 1, :size],
                         token_type_ids[row : row + 1, :size], depth)
            if not hidden:
                hidden = [torch.zeros((n, length, layer.shape[-1]), dtype=layer.dtype) for layer in alone]
            for whole, layer in zip(hidden, alone):
                whole[row, :size] = layer[0]
        return hidden
