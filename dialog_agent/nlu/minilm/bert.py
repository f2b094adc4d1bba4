"""What a BERT checkpoint must be for the encoder's forward pass (`bert_graph.py`): the
shape its `config.json` gives, and its safetensors weights checked against that shape.

The frozen encoder needs only the arithmetic, not `transformers` or torch (whose imports
alone cost seconds and hundreds of MB at every start of `predict`, `chat` or `test`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dialog_agent.nlu.minilm.ops import FLOAT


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
