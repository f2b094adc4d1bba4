"""The arithmetic the MiniLM encoder's linear layers run in, and the flag that picks it.

No torch import here: the command line declares the flag at start-up. `minilm/dense.py`
computes each precision; docs/nlu.md ("Speed per request") has the numbers behind the default.
"""
from __future__ import annotations

import argparse

PRECISIONS = ("fp32", "int8")
# fp32 is the exact forward pass (equal to transformers' BertModel to 1e-5), and the default:
# int8 reads a quarter of the weight bytes and was within the noise of our sets, but it
# changes some outputs of the retrained default decoder and did not reach the speed target
# (docs/nlu.md, "Speed per request"), so it is an option until it earns the default.
DEFAULT_ENCODER_PRECISION = "fp32"


class PrecisionError(ValueError):
    """A precision name the encoder does not compute in."""


def check_precision(precision: object) -> str:
    """`precision` when it is one of PRECISIONS (PrecisionError otherwise)."""
    if precision not in PRECISIONS:
        raise PrecisionError(f"precision must be one of {', '.join(PRECISIONS)}, not {precision!r}")
    return precision  # type: ignore[return-value]


def add_precision_flag(parser: argparse.ArgumentParser) -> None:
    """`--encoder-precision fp32|int8` (default: the model card's, else DEFAULT_ENCODER_PRECISION)."""
    parser.add_argument("--encoder-precision", choices=PRECISIONS, default=None,
                        help="arithmetic of the MiniLM encoder's linear layers: int8 (dynamic quantisation, "
                        "faster) or fp32 (exact); default: the model card's encoder_precision, else "
                        f"{DEFAULT_ENCODER_PRECISION}")
