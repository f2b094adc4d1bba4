"""The one way to load an NLU: the directory's model card picks the model kind, and the
directory carries the domain the model was trained for (`domains.model_dir`)."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.ranking import RankedNLU
from dialog_agent.paths import nlu_model_dir

if TYPE_CHECKING:
    from dialog_agent.domains import Domain


def load_nlu(model_dir: str | Path | None = None,
             domain: "Domain | str | Path | None" = None) -> RankedNLU:
    """Load a model directory, or an embedded model by name (None: the default, see
    `paths.DEFAULT_MODEL`, or the model of `domain`). Raises CheckpointError.

    A card of kind `dialog-agent-minilm-nlu` loads as a `MiniLmNLU` (frozen MiniLM encoder +
    pointer decoder, run by ONNX Runtime and numpy: no torch is imported), anything else as a
    `T5NLU` checkpoint (torch, imported here, its threads those `threads.set_threads` chose);
    both have the same interface.

    The NLU comes back with its domain (`nlu.domain`): the one the directory carries, or
    `domain` when one is given (it must have the model's verbs)."""
    from dialog_agent.domains import DomainError, load_domain
    from dialog_agent.domains.model_dir import check_fits, model_domain

    try:
        chosen = load_domain(domain) if domain is not None else None
    except DomainError as error:
        raise CheckpointError(str(error)) from None
    directory = nlu_model_dir(model_dir if model_dir is not None or chosen is None else domain_model(chosen))
    try:
        if chosen is not None:  # before the weights are read: a wrong pair fails at once
            check_fits(chosen, _card_of(directory), directory)
        nlu = _load_kind(directory)
        nlu.domain = chosen if chosen is not None else model_domain(directory, nlu.card)
    except DomainError as error:
        raise CheckpointError(str(error)) from None
    return nlu


def _card_of(directory: Path) -> dict:
    """The model card of a directory as JSON ({} when there is none or it is unreadable:
    the model's own loader reports that)."""
    import json

    try:
        card = json.loads((Path(directory) / "model_card.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return card if isinstance(card, dict) else {}


def served_domain(model_dir: str | Path | None = None, domain: "Domain | str | Path | None" = None) -> "Domain":
    """The domain an NLU of `model_dir` (or of `domain`) will serve, known before the model
    is loaded (its card is read, not its weights): the chat shows its scene meanwhile.
    Raises CheckpointError."""
    from dialog_agent.domains import DomainError, load_domain
    from dialog_agent.domains.model_dir import model_domain

    try:
        if domain is not None:
            return load_domain(domain)
        directory = nlu_model_dir(model_dir)
        return model_domain(directory, _card_of(directory))
    except (DomainError, OSError, ValueError) as error:
        raise CheckpointError(str(error)) from None


def domain_model(domain: "Domain") -> str | Path:
    """The model a domain runs with when no `--model` is given: the default embedded model
    for the kitchen, the model a shipped domain ships in its folder. CheckpointError else."""
    from dialog_agent.domains import DEFAULT_DOMAIN
    from dialog_agent.domains.loader import is_shipped
    from dialog_agent.domains.model_dir import shipped_model_dir

    if is_shipped(domain) and domain.name == DEFAULT_DOMAIN:
        return nlu_model_dir(None)
    folder = shipped_model_dir(domain.name) if is_shipped(domain) else None
    if folder is None:
        raise CheckpointError(f"the domain {domain.name} ships no trained model: give --model DIR "
                              "(a model trained with `dialog-agent train --domain ...`)")
    return folder


def _load_kind(directory: Path) -> RankedNLU:
    from dialog_agent.nlu.minilm.files import is_minilm_dir

    if is_minilm_dir(directory):
        from dialog_agent.nlu.minilm.files import load_minilm_nlu

        return load_minilm_nlu(directory)
    from dialog_agent.nlu.t5.model import load_t5_nlu
    from dialog_agent.nlu.threads import apply_to_torch

    apply_to_torch()
    return load_t5_nlu(directory)
