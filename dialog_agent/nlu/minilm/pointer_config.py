"""The pointer decoder's shape and output ids, without a tensor library: what the run-time
engine (`pointer_runtime.py`, numpy), the loader and the training modules (`pointer.py`,
torch) all read.

Output ids: 0 = start, 1 = end, 2 = `#`, 3 = `,`, 4.. = verbs; `fixed + j` copies piece j.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

START, END, HASH, COMMA = 0, 1, 2, 3
SPECIAL = 4


@dataclass
class PointerConfig:
    """Shape of the decoder; `verbs` fixes the verb ids (index + SPECIAL)."""

    feature_width: int
    verbs: list[str] = field(default_factory=list)
    d_model: int = 256
    heads: int = 4
    d_ff: int = 1024
    adapter_layers: int = 1
    decoder_layers: int = 2
    max_length: int = 16
    max_pieces: int = 128
    dropout: float = 0.1

    @property
    def fixed(self) -> int:
        return SPECIAL + len(self.verbs)

    def to_dict(self) -> dict:
        return asdict(self)


def _linear(names: dict, name: str, out: int, into: int) -> None:
    names[name + ".weight"], names[name + ".bias"] = (out, into), (out,)


def _norm(names: dict, name: str, d: int) -> None:
    names[name + ".weight"], names[name + ".bias"] = (d,), (d,)


def _block(names: dict, p: str, config: PointerConfig, cross: bool) -> None:
    d, ff = config.d_model, config.d_ff
    _norm(names, p + "norm1", d)
    _linear(names, p + "qkv", 3 * d, d)
    _linear(names, p + "out", d, d)
    if cross:
        _norm(names, p + "norm2", d)
        _linear(names, p + "cross_q", d, d)
        _linear(names, p + "cross_kv", 2 * d, d)
        _linear(names, p + "cross_out", d, d)
    _norm(names, p + "norm3", d)
    _linear(names, p + "ff1", ff, d)
    _linear(names, p + "ff2", d, ff)


def decoder_shapes(config: PointerConfig) -> dict[str, tuple[int, ...]]:
    """Every weight of the decoder (the names `pointer.PointerDecoder.state_dict` has) and its
    shape, so a weights file is checked before anything is built from it."""
    d = config.d_model
    names: dict[str, tuple[int, ...]] = {}
    _linear(names, "in_proj", d, config.feature_width)
    _norm(names, "in_norm", d)
    for i in range(config.adapter_layers):
        _block(names, f"adapter.{i}.", config, cross=False)
    _norm(names, "memory_norm", d)
    names["fixed_embed.weight"] = (config.fixed, d)
    _linear(names, "copy_embed", d, d)
    names["positions.weight"] = (config.max_length, d)
    for i in range(config.decoder_layers):
        _block(names, f"blocks.{i}.", config, cross=True)
    _norm(names, "final_norm", d)
    _linear(names, "fixed_head", config.fixed, d)
    _linear(names, "pointer_q", d, d)
    _linear(names, "pointer_k", d, d)
    return names
