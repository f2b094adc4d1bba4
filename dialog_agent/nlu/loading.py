"""The one way to load an NLU: the directory's model card picks the model kind."""
from __future__ import annotations

from pathlib import Path

from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.ranking import RankedNLU
from dialog_agent.paths import nlu_model_dir


def load_nlu(model_dir: str | Path | None = None, encoder_precision: str | None = None) -> RankedNLU:
    """Load a model directory, or an embedded model by name (None: the default, see
    `paths.DEFAULT_MODEL`). Raises CheckpointError.

    A card of kind `dialog-agent-minilm-nlu` loads as a `MiniLmNLU` (frozen MiniLM encoder +
    pointer decoder), anything else as a `T5NLU` checkpoint; both have the same interface.
    `encoder_precision` (`fp32`/`int8`, None: the card's or the default) is the MiniLM
    encoder's; a T5 model has no such choice (CheckpointError when one is asked for)."""
    directory = nlu_model_dir(model_dir)
    from dialog_agent.nlu.minilm.files import is_minilm_dir

    if is_minilm_dir(directory):
        from dialog_agent.nlu.minilm.files import load_minilm_nlu

        return load_minilm_nlu(directory, precision=encoder_precision)
    if encoder_precision is not None:
        raise CheckpointError(f"{directory}: a T5 model has no encoder precision to choose "
                              "(--encoder-precision is for MiniLM models)")
    from dialog_agent.nlu.t5.model import load_t5_nlu

    return load_t5_nlu(directory)
