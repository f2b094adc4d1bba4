"""Building the service's parts: the manager factory over one (micro-batched) NLU.

`manager_factory` is what `create_app` takes: called once per request with that request's
perception view, it returns a `DialogManager` sharing the NLU, clarifier, store and clock.
`load_service_nlu` loads the embedded model (or a checkpoint) and wraps it for batching.
"""
from __future__ import annotations

import time
from typing import Any, Callable

from dialog_agent.dialog.manager import DialogManager
from dialog_agent.perception.base import PerceptionProvider
from dialog_agent.serve.batching import BatchingNLU
from dialog_agent.serve.conversations import ManagerFactory

Clock = Callable[[], float]


def manager_factory(nlu: Any, clarifier: Any, store: Any, *, clock: Clock = time.time,
                    **dialog_options: Any) -> ManagerFactory:
    """A factory of managers over shared parts. The clock defaults to wall-clock time, the
    one clock that means the same on every server sharing a store (pointing windows)."""
    DialogManager(nlu, clarifier, None, clock=clock, **dialog_options)  # check the options once

    def make(perception: PerceptionProvider | None) -> DialogManager:
        return DialogManager(nlu, clarifier, perception, clock=clock, store=store,
                             **dialog_options)

    return make


def load_service_nlu(model: str | None, threads: int = 1, domain=None) -> BatchingNLU:
    """The NLU a server runs on (of `domain` when no model is named), micro-batched.
    Raises CheckpointError / OSError / ValueError."""
    import torch

    from dialog_agent.nlu.loading import load_nlu

    torch.set_num_threads(max(1, threads))
    return BatchingNLU(load_nlu(model, domain=domain))
