"""How many CPU threads the NLU's arithmetic may use, set without importing torch.

The MiniLM NLU runs on ONNX Runtime, whose sessions take their intra-op thread count when
they are made (`minilm/onnx_graph.session` reads `chosen_threads`). A model that runs on
torch (the scratch T5, CLIP) imports it later: `apply_to_torch` gives it the same count
then, and `set_threads` sets torch's too when it is already loaded. One short sentence
decodes fastest on one thread (docs/nlu.md §5).
"""
from __future__ import annotations

import sys

_chosen: list[int] = []  # the count last asked for (empty: the libraries' own defaults)


def set_threads(count: int) -> None:
    """Use at most `count` (>= 1) threads for the NLU sessions made from now on, and for
    torch's when it is (or, through `apply_to_torch`, once it gets) imported."""
    _chosen[:] = [max(1, int(count))]
    if "torch" in sys.modules:
        apply_to_torch()


def chosen_threads() -> int | None:
    """The count `set_threads` was given last (None: never called)."""
    return _chosen[0] if _chosen else None


def apply_to_torch() -> None:
    """Give torch the count `set_threads` chose (nothing when none was)."""
    if _chosen:
        import torch

        torch.set_num_threads(_chosen[0])
