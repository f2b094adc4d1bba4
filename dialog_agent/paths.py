"""Where the project finds the data files it ships inside the package."""
from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
# The compact T5 trained from scratch: the baseline, and the model for users without the wheel.
EMBEDDED_NLU_DIR = PACKAGE_DIR / "embedded" / "nlu"
# The frozen pretrained MiniLM encoder (pinned wheel) + our trained pointer decoder.
EMBEDDED_MINILM_NLU_DIR = PACKAGE_DIR / "embedded" / "nlu_minilm"

# The NLU models that ship inside the package, by the name `--model` accepts, and the default.
EMBEDDED_MODELS = {"minilm": EMBEDDED_MINILM_NLU_DIR, "scratch": EMBEDDED_NLU_DIR}
DEFAULT_MODEL = "minilm"
MODEL_HELP = (f"NLU model directory, or an embedded model: {', '.join(EMBEDDED_MODELS)} "
              f"(default: {DEFAULT_MODEL})")


def _embedded_name(value: str | Path | None) -> str | None:
    """The embedded model `--model VALUE` names (None: the default), or None for a path:
    a name counts only when no directory of that name exists here."""
    if value is None:
        return DEFAULT_MODEL
    return str(value) if str(value) in EMBEDDED_MODELS and not Path(value).exists() else None


def nlu_model_dir(value: str | Path | None = None) -> Path:
    """The model directory `--model VALUE` means: None is the default embedded model, an
    embedded model's name (when no such directory exists here) is that model, else a path."""
    name = _embedded_name(value)
    return EMBEDDED_MODELS[name] if name is not None else Path(value)


def model_name(value: str | Path | None = None) -> str:
    """How to name the model in messages: 'embedded minilm model' or the path given."""
    name = _embedded_name(value)
    return f"embedded {name} model" if name is not None else str(value)


def epic_dir() -> Path:
    """The EPIC-KITCHENS-100 narrations and class tables shipped as package data
    (CC BY-NC 4.0, see its LICENSE.txt): the kitchen domain's activities (its domain file
    names the folder); `data generate --epic-dir` reads another copy."""
    from dialog_agent.domains import kitchen_domain

    folder = kitchen_domain().activities.epic_dir
    assert folder is not None  # the shipped kitchen domain names it
    return folder
