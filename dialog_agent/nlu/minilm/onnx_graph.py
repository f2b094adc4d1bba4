"""Building an ONNX graph node by node, and the ONNX Runtime session that runs it: the
parts `bert_graph.py` (the encoder) and `pointer_graph.py` (a decoder step) share."""
from __future__ import annotations

import math

import numpy as np

from dialog_agent.nlu.minilm import onnx_proto as proto
from dialog_agent.nlu.minilm.ops import FLOAT


class Graph:
    """Nodes and initializers, named in the order they are added."""

    def __init__(self) -> None:
        self.nodes: list[proto.Message] = []
        self.initializers: list[proto.Message] = []
        self.count = 0

    def const(self, array: np.ndarray) -> str:
        name = f"c{len(self.initializers)}"
        self.initializers.append(proto.tensor(name, np.asarray(array)))
        return name

    def shape(self, *dims: int) -> str:
        return self.const(np.array(dims, np.int64))

    def op(self, op: str, *inputs: str, output: str | None = None, **attributes) -> str:
        return self.ops(op, *inputs, outputs=[output] if output else 1, **attributes)[0]

    def ops(self, op: str, *inputs: str, outputs: int | list[str] = 1, **attributes) -> list[str]:
        """A node of several outputs (`outputs`: how many, or their names)."""
        if isinstance(outputs, int):
            outputs = [f"t{self.count + 1 + i}" for i in range(outputs)]
        self.count += len(outputs)
        self.nodes.append(proto.node(op, list(inputs), outputs, **attributes))
        return outputs

    def layer_norm(self, x: str, weight: np.ndarray, bias: np.ndarray, eps: float) -> str:
        return self.op("LayerNormalization", x, self.const(weight), self.const(bias), axis=-1, epsilon=float(eps))

    def gelu(self, x: str) -> str:
        """x * 0.5 * (1 + erf(x / sqrt 2)) (ONNX Runtime fuses it into one kernel)."""
        erf = self.op("Erf", self.op("Mul", x, self.const(np.array(1 / math.sqrt(2), FLOAT))))
        return self.op("Mul", self.op("Mul", x, self.const(np.array(0.5, FLOAT))),
                       self.op("Add", erf, self.const(np.array(1.0, FLOAT))))


def session(model: bytes):
    """An ONNX Runtime CPU session of `model` on the threads `threads.set_threads` chose (1
    when none was)."""
    import onnxruntime

    from dialog_agent.nlu.threads import chosen_threads

    options = onnxruntime.SessionOptions()
    options.intra_op_num_threads = chosen_threads() or 1
    options.inter_op_num_threads = 1
    options.log_severity_level = 3
    options.enable_cpu_mem_arena = False  # a request's few MB need no arena; it only grows the peak
    return onnxruntime.InferenceSession(model, options, providers=["CPUExecutionProvider"])
