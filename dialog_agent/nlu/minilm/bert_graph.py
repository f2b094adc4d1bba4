"""The BERT encoder as an ONNX graph run by ONNX Runtime, built at load time from the
checked weights of `bert.py`.

Why: at one short request the encoder's matrix products have a dozen rows, and there
numpy's BLAS (OpenBLAS) re-packs every weight matrix at every call; ONNX Runtime packs
the constant weights once when the session is made, and its kernels are 2-3x faster at
these shapes (docs/nlu.md §5). The graph is written with `onnx_proto` (no `onnx` package);
the hidden states are (pieces of all rows, width) matrices, so every linear layer is one
`Gemm` on the weights as stored (no transposed copies). `tests/test_nlu_minilm.py` checks
it against `transformers.BertModel` to 1e-5.
"""
from __future__ import annotations

import math

import numpy as np

from dialog_agent.nlu.minilm import onnx_proto as proto
from dialog_agent.nlu.minilm.bert import BertShape
from dialog_agent.nlu.minilm.onnx_graph import Graph, session
from dialog_agent.nlu.minilm.ops import FLOAT, key_bias


def _norm(g: Graph, x: str, state: dict, name: str, eps: float) -> str:
    return g.layer_norm(x, state[name + ".weight"], state[name + ".bias"], eps)


def _linear(g: Graph, x: str, weight: np.ndarray, bias: np.ndarray) -> str:
    """x @ weight.T + bias for a Linear's (out, in) weight and (rows, in) x."""
    return g.op("Gemm", x, g.const(weight), g.const(bias), transB=1)


def _layer(g: Graph, x: str, state: dict, p: str, shape: BertShape) -> str:
    d, heads = shape.hidden, shape.heads
    names = [p + f"attention.self.{name}" for name in ("query", "key", "value")]
    qkv = _linear(g, x, np.concatenate([state[n + ".weight"] for n in names]),
                  np.concatenate([state[n + ".bias"] for n in names]))
    q, k, v = (g.op("Reshape", part, "heads_shape") for part in g.ops("Split", qkv, outputs=3, axis=-1))
    q, v = (g.op("Transpose", part, perm=[0, 2, 1, 3]) for part in (q, v))  # (N, heads, L, dk)
    scores = g.op("Mul", g.op("MatMul", q, g.op("Transpose", k, perm=[0, 2, 3, 1])),
                  g.const(np.array(1.0 / math.sqrt(d // heads), FLOAT)))
    probs = g.op("Softmax", g.op("Add", scores, "bias"), axis=-1)
    context = g.op("Reshape", g.op("Transpose", g.op("MatMul", probs, v), perm=[0, 2, 1, 3]), "flat_shape")
    attended = _linear(g, context, state[p + "attention.output.dense.weight"], state[p + "attention.output.dense.bias"])
    x = _norm(g, g.op("Add", x, attended), state, p + "attention.output.LayerNorm", shape.eps)
    h = _linear(g, x, state[p + "intermediate.dense.weight"], state[p + "intermediate.dense.bias"])
    out = _linear(g, g.gelu(h), state[p + "output.dense.weight"], state[p + "output.dense.bias"])
    return _norm(g, g.op("Add", x, out), state, p + "output.LayerNorm", shape.eps)


def bert_model(state: dict[str, np.ndarray], shape: BertShape, depth: int) -> bytes:
    """The serialized ONNX model of embeddings + the first `depth` layers. Inputs: `ids`,
    `types` (N, L), `positions` (L,), `bias` (N, 1, 1, L), `flat_shape` [N * L, hidden],
    `heads_shape` [N, L, heads, hidden / heads]; outputs h0 (embeddings) ... h<depth>, each
    (N * L, hidden)."""
    g = Graph()
    embedded = g.op("Add", g.op("Add", g.op("Gather", g.const(state["embeddings.word_embeddings.weight"]), "ids"),
                                g.op("Gather", g.const(state["embeddings.position_embeddings.weight"]), "positions")),
                    g.op("Gather", g.const(state["embeddings.token_type_embeddings.weight"]), "types"))
    hidden = [_norm(g, g.op("Reshape", embedded, "flat_shape"), state, "embeddings.LayerNorm", shape.eps)]
    for i in range(depth):
        hidden.append(_layer(g, hidden[-1], state, f"encoder.layer.{i}.", shape))
    outputs = [g.op("Identity", h, output=f"h{i}") for i, h in enumerate(hidden)]
    inputs = [proto.value_info("ids", proto.INT64, ["n", "l"]), proto.value_info("types", proto.INT64, ["n", "l"]),
              proto.value_info("positions", proto.INT64, ["l"]),
              proto.value_info("bias", proto.FLOAT, ["n", 1, 1, "l"]),
              proto.value_info("flat_shape", proto.INT64, [2]), proto.value_info("heads_shape", proto.INT64, [4])]
    return proto.serialize(g.nodes, g.initializers, inputs,
                           [proto.value_info(name, proto.FLOAT, ["rows", shape.hidden]) for name in outputs])


class OrtBert:
    """BERT's hidden states for the first `depth` layers, run by one ONNX Runtime session
    (the weights are packed into it when it is made, and not kept twice)."""

    def __init__(self, state: dict[str, np.ndarray], shape: BertShape, depth: int | None = None) -> None:
        """Empties `state`: once the model bytes hold the weights, the arrays are let go
        before the session copies them (the peak memory of a start is three copies, not four)."""
        self.shape = shape
        self.depth = shape.layers if depth is None else depth
        self.parameter_count = sum(int(value.size) for value in state.values())
        self.layers = list(range(shape.layers))  # what `MiniLmEncoder.features` counts
        model = bert_model(state, shape, self.depth)
        state.clear()
        self.session = session(model)

    def __call__(self, input_ids: np.ndarray, attention_mask: np.ndarray, token_type_ids: np.ndarray,
                 depth: int | None = None) -> list[np.ndarray]:
        """Hidden states [embeddings, layer 1, ..., layer `depth`] (N, L, d) float32; `depth`
        at most the one the session was built for."""
        depth = self.depth if depth is None else depth
        if depth > self.depth:
            raise ValueError(f"this encoder was built for {self.depth} layers, not {depth}")
        n, length = input_ids.shape
        d = self.shape.hidden
        feeds = {"ids": input_ids.astype(np.int64, copy=False), "types": token_type_ids.astype(np.int64, copy=False),
                 "positions": np.arange(length, dtype=np.int64), "bias": key_bias(np.asarray(attention_mask) != 0),
                 "flat_shape": np.array([n * length, d], np.int64),
                 "heads_shape": np.array([n, length, self.shape.heads, d // self.shape.heads], np.int64)}
        outputs = self.session.run([f"h{i}" for i in range(depth + 1)], feeds)
        return [h.reshape(n, length, d) for h in outputs]
