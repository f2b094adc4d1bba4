"""How many CPU threads the NLU's arithmetic may use, set without importing torch.

The MiniLM NLU runs on numpy, whose matrix products use the BLAS library numpy loaded
(OpenBLAS); `threadpoolctl` caps that library's threads at run time, whatever was imported
first. A model that runs on torch (the scratch T5, CLIP) imports it later: `apply_to_torch`
gives it the same count then, and `set_threads` sets torch's too when it is already loaded.
One short sentence decodes fastest on one thread (docs/nlu.md §5).
"""
from __future__ import annotations

import sys

_chosen: list[int] = []  # the count last asked for (empty: the libraries' own defaults)
_limits: list = []  # the threadpoolctl limiter, kept so the limit holds for the process


def set_threads(count: int) -> None:
    """Use at most `count` (>= 1) threads for the NLU's BLAS calls, and for torch's when it is
    (or, through `apply_to_torch`, once it gets) imported."""
    import numpy  # noqa: F401 (loads the BLAS library the limit applies to)
    from threadpoolctl import threadpool_limits

    count = max(1, int(count))
    _chosen[:] = [count]
    _limits[:] = [threadpool_limits(limits=count, user_api="blas")]
    if "torch" in sys.modules:
        apply_to_torch()


def chosen_threads() -> int | None:
    """The count `set_threads` was given last (None: never called)."""
    return _chosen[0] if _chosen else None


def apply_to_torch() -> None:
    """Give torch the count `set_threads` chose (nothing when none was chosen)."""
    if _chosen:
        import torch

        torch.set_num_threads(_chosen[0])
