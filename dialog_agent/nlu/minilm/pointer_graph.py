"""One decoding step of the pointer decoder as an ONNX graph (ONNX Runtime), for all beam
hypotheses of a batch: embedded tokens and the cached keys/values in, log-probabilities and
the grown caches out.

Why: a step is two blocks of six small matrix products over four rows plus some forty
elementwise ops; in numpy each op is a call of a few microseconds, and the products re-pack
their weights each time. One session run per step does the same arithmetic in fused
kernels on weights packed once (docs/nlu.md §5). Input names: `x` (rows, d); per block i
`cache{i}` (rows, 2, heads, positions, dk), `mk{i}` (sources, heads, dk, L) (keys,
transposed), `mv{i}` (sources, heads, L, dk); `bias` (sources, 1, 1, L); `keys` (sources,
d, L), scaled; `pointer_bias` (sources, 1, L); `rows_shape` [rows, d], `beam_shape`
[sources, beams, heads, dk], `query_shape` [sources, beams, d], `logits_shape` [rows, L].
"""
from __future__ import annotations

import math

import numpy as np

from dialog_agent.nlu.minilm import onnx_proto as proto
from dialog_agent.nlu.minilm.onnx_graph import Graph
from dialog_agent.nlu.minilm.ops import FLOAT


def _linear(g: Graph, x: str, weight: tuple[np.ndarray, np.ndarray]) -> str:
    """x @ W + b for an (in, out) W."""
    return g.op("Gemm", x, g.const(weight[0]), g.const(weight[1]))


def _block(g: Graph, x: str, w: dict, i: int, heads: int, d: int, eps: float) -> tuple[str, str]:
    dk = d // heads
    h = g.layer_norm(x, *w["norm1"], eps)
    qkv = g.op("Reshape", _linear(g, h, w["qkv"]), g.shape(-1, 3, heads, 1, dk))
    q, kv = g.ops("Split", qkv, g.const(np.array([1, 2], np.int64)), outputs=2, axis=1)
    cache = g.op("Concat", f"cache{i}", kv, output=f"cache_out{i}", axis=3)
    k, v = (g.op("Squeeze", part, g.shape(1)) for part in g.ops("Split", cache, outputs=2, axis=1))
    q = g.op("Squeeze", q, g.shape(1))  # (rows, heads, 1, dk)
    scale = g.const(np.array(1.0 / math.sqrt(dk), FLOAT))
    scores = g.op("Mul", g.op("MatMul", q, g.op("Transpose", k, perm=[0, 1, 3, 2])), scale)
    attended = g.op("Reshape", g.op("MatMul", g.op("Softmax", scores, axis=-1), v), "rows_shape")
    x = g.op("Add", x, _linear(g, attended, w["out"]))
    h = g.layer_norm(x, *w["norm2"], eps)
    q = g.op("Transpose", g.op("Reshape", _linear(g, h, w["cross_q"]), "beam_shape"), perm=[0, 2, 1, 3])
    scores = g.op("Add", g.op("Mul", g.op("MatMul", q, f"mk{i}"), scale), "bias")  # (sources, heads, beams, L)
    attended = g.op("MatMul", g.op("Softmax", scores, axis=-1), f"mv{i}")
    x = g.op("Add", x, _linear(g, g.op("Reshape", g.op("Transpose", attended, perm=[0, 2, 1, 3]), "rows_shape"),
                               w["cross_out"]))
    h = g.layer_norm(x, *w["norm3"], eps)
    return g.op("Add", x, _linear(g, g.gelu(_linear(g, h, w["ff1"])), w["ff2"])), cache


def step_model(runtime) -> bytes:  # noqa: ANN001 (a PointerRuntime: its weights and shape)
    """The serialized ONNX model of one step of `runtime`'s decoder (see module doc)."""
    g = Graph()
    d, heads, blocks = runtime.config.d_model, runtime.heads, len(runtime.blocks)
    x = "x"
    for i, w in enumerate(runtime.blocks):
        x, _ = _block(g, x, w, i, heads, d, runtime.eps)
    h = g.layer_norm(x, *runtime.final_norm, runtime.eps)
    fixed = _linear(g, h, runtime.fixed_head)
    query = g.op("Reshape", _linear(g, h, runtime.pointer_q), "query_shape")
    pointer = g.op("Reshape", g.op("Add", g.op("MatMul", query, "keys"), "pointer_bias"), "logits_shape")
    g.op("LogSoftmax", g.op("Concat", fixed, pointer, axis=-1), output="logp", axis=-1)
    dk = d // heads
    inputs = [proto.value_info("x", proto.FLOAT, ["rows", d])]
    for i in range(blocks):
        inputs += [proto.value_info(f"cache{i}", proto.FLOAT, ["rows", 2, heads, "p", dk]),
                   proto.value_info(f"mk{i}", proto.FLOAT, ["n", heads, dk, "l"]),
                   proto.value_info(f"mv{i}", proto.FLOAT, ["n", heads, "l", dk])]
    inputs += [proto.value_info("bias", proto.FLOAT, ["n", 1, 1, "l"]), proto.value_info("keys", proto.FLOAT, ["n", d, "l"]),
               proto.value_info("pointer_bias", proto.FLOAT, ["n", 1, "l"])]
    inputs += [proto.value_info(name, proto.INT64, [size]) for name, size in
               (("rows_shape", 2), ("beam_shape", 4), ("query_shape", 3), ("logits_shape", 2))]
    outputs = [proto.value_info("logp", proto.FLOAT, ["rows", "w"])]
    outputs += [proto.value_info(f"cache_out{i}", proto.FLOAT, ["rows", 2, heads, "p1", dk]) for i in range(blocks)]
    return proto.serialize(g.nodes, g.initializers, inputs, outputs)


def _dense(g: Graph, x: str, weight: tuple[np.ndarray, np.ndarray]) -> str:
    """x @ W + b for (N, L, in) x and an (in, out) W."""
    return g.op("Add", g.op("MatMul", x, g.const(weight[0])), g.const(weight[1]))


def _heads(g: Graph, x: str, perm: list[int]) -> str:
    """(N, L, d) -> (N, heads, L, dk) (perm [0, 2, 1, 3]) or its keys' transpose ([0, 2, 3, 1])."""
    return g.op("Transpose", g.op("Reshape", x, "heads_shape"), perm=perm)


def memory_model(runtime) -> bytes:  # noqa: ANN001 (a PointerRuntime: its weights and shape)
    """The serialized ONNX model of the decoder's memory over a batch, once per request.
    Inputs `features` (N, L, width), `bias` (N, 1, 1, L), `heads_shape` [N, L, heads, dk],
    `flat_shape` [N, L, d]; outputs `copy` (N, L, d), `keys` (N, d, L) (scaled) and per block
    `mk{i}` (N, heads, dk, L), `mv{i}` (N, heads, L, dk), as `step_model` reads them."""
    g = Graph()
    d, eps = runtime.config.d_model, runtime.eps
    x = g.layer_norm(_dense(g, "features", runtime.in_proj), *runtime.in_norm, eps)
    scale = g.const(np.array(1.0 / math.sqrt(d // runtime.heads), FLOAT))
    for w in runtime.adapter:
        h = g.layer_norm(x, *w["norm1"], eps)
        q, k, v = g.ops("Split", _dense(g, h, w["qkv"]), outputs=3, axis=-1)
        scores = g.op("Add", g.op("Mul", g.op("MatMul", _heads(g, q, [0, 2, 1, 3]), _heads(g, k, [0, 2, 3, 1])),
                                  scale), "bias")
        attended = g.op("MatMul", g.op("Softmax", scores, axis=-1), _heads(g, v, [0, 2, 1, 3]))
        attended = g.op("Reshape", g.op("Transpose", attended, perm=[0, 2, 1, 3]), "flat_shape")
        x = g.op("Add", x, _dense(g, attended, w["out"]))
        x = g.op("Add", x, _dense(g, g.gelu(_dense(g, g.layer_norm(x, *w["norm3"], eps), w["ff1"])), w["ff2"]))
    memory = g.layer_norm(x, *runtime.memory_norm, eps)
    g.op("Identity", _dense(g, memory, runtime.copy_embed), output="copy")
    keys = g.op("Mul", _dense(g, memory, runtime.pointer_k), g.const(np.array(1.0 / math.sqrt(d), FLOAT)))
    g.op("Transpose", keys, output="keys", perm=[0, 2, 1])
    for i, w in enumerate(runtime.blocks):
        k, v = g.ops("Split", _dense(g, memory, w["cross_kv"]), outputs=2, axis=-1)
        g.op("Identity", _heads(g, k, [0, 2, 3, 1]), output=f"mk{i}")
        g.op("Identity", _heads(g, v, [0, 2, 1, 3]), output=f"mv{i}")
    dk = d // runtime.heads
    inputs = [proto.value_info("features", proto.FLOAT, ["n", "l", runtime.config.feature_width]),
              proto.value_info("bias", proto.FLOAT, ["n", 1, 1, "l"]),
              proto.value_info("heads_shape", proto.INT64, [4]), proto.value_info("flat_shape", proto.INT64, [3])]
    outputs = [proto.value_info("copy", proto.FLOAT, ["n", "l", d]), proto.value_info("keys", proto.FLOAT, ["n", d, "l"])]
    for i in range(len(runtime.blocks)):
        outputs += [proto.value_info(f"mk{i}", proto.FLOAT, ["n", runtime.heads, dk, "l"]),
                    proto.value_info(f"mv{i}", proto.FLOAT, ["n", runtime.heads, "l", dk])]
    return proto.serialize(g.nodes, g.initializers, inputs, outputs)
