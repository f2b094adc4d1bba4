"""The one way to load an NLU: the directory's model card picks the model kind."""
from __future__ import annotations

from pathlib import Path

from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.ranking import RankedNLU
from dialog_agent.paths import nlu_model_dir


def load_nlu(model_dir: str | Path | None = None) -> RankedNLU:
    """Load a model directory, or an embedded model by name (None: the default, see
    `paths.DEFAULT_MODEL`). Raises CheckpointError.

    A card of kind `dialog-agent-minilm-nlu` loads as a `MiniLmNLU` (frozen MiniLM encoder +
    pointer decoder, all numpy: no torch is imported), anything else as a `T5NLU` checkpoint
    (torch, imported here, its threads those `threads.set_threads` chose); both have the
    same interface."""
    directory = nlu_model_dir(model_dir)
    from dialog_agent.nlu.minilm.files import is_minilm_dir

    if is_minilm_dir(directory):
        from dialog_agent.nlu.minilm.files import load_minilm_nlu

        return load_minilm_nlu(directory)
    from dialog_agent.nlu.t5.model import load_t5_nlu
    from dialog_agent.nlu.threads import apply_to_torch

    apply_to_torch()
    return load_t5_nlu(directory)
