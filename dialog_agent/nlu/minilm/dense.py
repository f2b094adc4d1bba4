"""One linear layer at inference, `x @ W + b`, in fp32 or int8 (dynamic quantisation).

At one short request per call the frozen encoder's matrix products read every weight once
per request, so their speed is the speed of reading the weights: int8 weights are a quarter
of the bytes, and the int8 kernels (VNNI/AMX where the CPU has them) are faster than fp32
at these shapes. The activations are quantised per call (per tensor, dynamic), the weights
per output channel. fp32 computes exactly what the plain forward pass always did.
"""
from __future__ import annotations

import warnings

import torch

from dialog_agent.nlu.precision import PrecisionError, check_precision


def int8_available() -> bool:
    """Whether this torch build has the quantized CPU kernels (torch 2.14 marks them
    deprecated; a build without them computes fp32 only)."""
    try:
        torch.ops.quantized.linear_dynamic.default  # noqa: B018 (resolving it is the check)
    except (AttributeError, RuntimeError):
        return False
    return any(engine != "none" for engine in torch.backends.quantized.supported_engines)


def _int8_packed(weight: torch.Tensor, bias: torch.Tensor):
    """`weight` (out, in) quantised symmetrically per output channel, packed for the CPU kernels,
    and the op that multiplies by it (its overload itself: `torch.ops.quantized.linear_dynamic`
    resolves it in Python at every call, a tenth of the layer's time at one request's shapes)."""
    if not int8_available():
        raise PrecisionError("int8 needs torch's quantized CPU kernels, which this torch lacks: use fp32")
    scales = (weight.abs().amax(dim=1) / 127.0).clamp(min=1e-12).double()
    zero_points = torch.zeros(weight.shape[0], dtype=torch.long)
    with warnings.catch_warnings():  # torch 2.14 warns that quantized tensors are deprecated (docs/nlu.md)
        warnings.simplefilter("ignore", UserWarning)
        quantized = torch.quantize_per_channel(weight.contiguous(), scales, zero_points, 0, torch.qint8)
    return torch.ops.quantized.linear_prepack(quantized, bias.contiguous()), torch.ops.quantized.linear_dynamic.default


class Dense:
    """`x @ weight + bias` for x (..., in); `weight` is the (in, out) transpose of a Linear's."""

    def __init__(self, weight: torch.Tensor, bias: torch.Tensor, precision: str = "fp32") -> None:
        self.precision = check_precision(precision)
        self._packed, self._int8_op = _int8_packed(weight.t(), bias) if precision == "int8" else (None, None)
        # int8 keeps only the packed copy: the fp32 one would be 4x its memory, unused
        self.weight, self.bias = (weight, bias) if self._packed is None else (None, None)

    def __call__(self, x: torch.Tensor, residual: torch.Tensor | None = None) -> torch.Tensor:
        """The layer's output, added to `residual` when given (fp32 sums in the order the plain
        forward pass always did: residual + product + bias, so its bits are unchanged)."""
        if self._packed is not None:
            out = self._int8_op(x, self._packed, False)
            return out if residual is None else residual + out
        if residual is None:
            if x.dim() == 2:  # the decoder's rows: one fused call, as its fast step always did
                return torch.addmm(self.bias, x, self.weight)
            return torch.matmul(x, self.weight) + self.bias
        return residual + torch.matmul(x, self.weight) + self.bias
