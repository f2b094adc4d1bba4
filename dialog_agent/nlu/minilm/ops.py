"""The float type of the MiniLM NLU's arrays and the one mask both of its ONNX graphs read.

At run time the NLU needs no tensor library: ONNX Runtime computes (`bert_graph.py`,
`pointer_graph.py`) and numpy holds the arrays; importing torch alone costs seconds and
over 600 MB at every start of `predict`, `chat` or `test`.
"""
from __future__ import annotations

import numpy as np

FLOAT = np.float32


def key_bias(mask: np.ndarray) -> np.ndarray:
    """(N, L) bool (True = attend) -> (N, 1, 1, L) additive float32 bias, -inf elsewhere."""
    return np.where(mask, FLOAT(0.0), FLOAT(-np.inf)).astype(FLOAT)[:, None, None, :]
