"""The real NLU as the story and service tests load it: on one thread (one short sentence
at a time decodes fastest on one, docs/nlu.md §5), without importing torch."""
from __future__ import annotations

from typing import Any


def load_one_thread_nlu(**kwargs: Any) -> Any:
    """`load_nlu(**kwargs)` with its sessions on one thread."""
    from dialog_agent.nlu.loading import load_nlu
    from dialog_agent.nlu.threads import set_threads

    set_threads(1)
    return load_nlu(**kwargs)
