"""The numpy arithmetic both halves of the MiniLM NLU run on: layer norm, exact GELU,
attention, log-softmax, all in float32.

At run time the NLU needs only this arithmetic over one short sentence, not a tensor
library: numpy's per-call cost is a microsecond where torch's is several, and importing
torch alone costs seconds and over 600 MB at every start of `predict`, `chat` or `test`.
Each function computes what the torch op of the same name does (`tests/test_nlu_numpy.py`
compares them to 1e-5).
"""
from __future__ import annotations

import numpy as np

FLOAT = np.float32

# erf by Abramowitz & Stegun 7.1.26 (|error| < 1.5e-7, 5e-7 in float32 arithmetic; GELU
# then stays within 5e-7 of the exact one, torch's within 1e-6): numpy has no erf, and
# scipy.special costs 0.5 s and 25 MB to import.
_ERF_P = 0.3275911
_ERF_A = (1.061405429, -1.453152027, 1.421413741, -0.284496736, 0.254829592)


def erf(x: np.ndarray) -> np.ndarray:
    """The error function, elementwise, float32 (within 5e-7 of the exact one)."""
    a = np.abs(x)
    t = 1.0 / (1.0 + FLOAT(_ERF_P) * a)
    poly = FLOAT(_ERF_A[0])
    for coefficient in _ERF_A[1:]:
        poly = poly * t + FLOAT(coefficient)
    return np.copysign(1.0 - poly * t * np.exp(-a * a), x).astype(FLOAT, copy=False)


def gelu(x: np.ndarray) -> np.ndarray:
    """GELU with erf (BERT's and `torch.nn.functional.gelu`'s default, not the tanh one)."""
    return FLOAT(0.5) * x * (FLOAT(1.0) + erf(x * FLOAT(0.7071067811865476)))


def layer_norm(x: np.ndarray, weight: np.ndarray, bias: np.ndarray, eps: float) -> np.ndarray:
    """Normalise the last axis (biased variance, as torch), then scale and shift."""
    mean = x.mean(axis=-1, keepdims=True)
    centred = x - mean
    variance = np.mean(centred * centred, axis=-1, keepdims=True)
    return centred / np.sqrt(variance + FLOAT(eps)) * weight + bias


def softmax(x: np.ndarray) -> np.ndarray:
    """Softmax over the last axis; a row of only -inf gives zeros, never NaN."""
    top = x.max(axis=-1, keepdims=True)
    e = np.exp(x - np.where(np.isfinite(top), top, FLOAT(0.0)))
    total = e.sum(axis=-1, keepdims=True)
    return e / np.where(total > 0, total, FLOAT(1.0))


def log_softmax(x: np.ndarray) -> np.ndarray:
    """log(softmax(x)) over the last axis (-inf stays -inf)."""
    top = x.max(axis=-1, keepdims=True)
    shifted = x - top
    return shifted - np.log(np.exp(shifted).sum(axis=-1, keepdims=True))


def attention(q: np.ndarray, k: np.ndarray, v: np.ndarray, bias: np.ndarray | None = None) -> np.ndarray:
    """softmax(q k^T / sqrt(d) + bias) v over (..., positions, d) arrays, as
    `scaled_dot_product_attention`; `bias` broadcasts to the score array."""
    scores = np.matmul(q, np.swapaxes(k, -1, -2)) * FLOAT(1.0 / np.sqrt(q.shape[-1]))
    if bias is not None:
        scores = scores + bias
    return np.matmul(softmax(scores), v)


def key_bias(mask: np.ndarray) -> np.ndarray:
    """(N, L) bool (True = attend) -> (N, 1, 1, L) additive float32 bias, -inf elsewhere."""
    return np.where(mask, FLOAT(0.0), FLOAT(-np.inf)).astype(FLOAT)[:, None, None, :]
