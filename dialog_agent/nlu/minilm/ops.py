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
    """The error function, elementwise, float32 (within 5e-7 of the exact one). In place on
    temporaries: at a few rows per call the cost is the number of numpy calls, not the math."""
    a = np.abs(x)
    t = a * FLOAT(_ERF_P)
    t += FLOAT(1.0)
    np.reciprocal(t, out=t)
    poly = t * FLOAT(_ERF_A[0])
    for coefficient in _ERF_A[1:]:
        poly += FLOAT(coefficient)
        poly *= t
    np.multiply(a, a, out=a)
    np.negative(a, out=a)
    np.exp(a, out=a)
    poly *= a
    np.subtract(FLOAT(1.0), poly, out=poly)
    return np.copysign(poly, x, out=poly)


def gelu(x: np.ndarray) -> np.ndarray:
    """GELU with erf (BERT's and `torch.nn.functional.gelu`'s default, not the tanh one)."""
    out = erf(x * FLOAT(0.7071067811865476))
    out += FLOAT(1.0)
    out *= x
    out *= FLOAT(0.5)
    return out


def layer_norm(x: np.ndarray, weight: np.ndarray, bias: np.ndarray, eps: float) -> np.ndarray:
    """Normalise the last axis (biased variance, as torch), then scale and shift."""
    scale = FLOAT(1.0 / x.shape[-1])
    centred = x - x.sum(axis=-1, keepdims=True) * scale
    variance = np.square(centred).sum(axis=-1, keepdims=True)
    variance *= scale
    variance += FLOAT(eps)
    np.sqrt(variance, out=variance)
    centred /= variance
    centred *= weight
    centred += bias
    return centred


def softmax(x: np.ndarray) -> np.ndarray:
    """Softmax over the last axis (each row needs one finite value: a -inf row is NaN)."""
    e = x - x.max(axis=-1, keepdims=True)
    np.exp(e, out=e)
    e /= e.sum(axis=-1, keepdims=True)
    return e


def log_softmax(x: np.ndarray) -> np.ndarray:
    """log(softmax(x)) over the last axis (-inf stays -inf)."""
    shifted = x - x.max(axis=-1, keepdims=True)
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
