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
              f"or a shipped domain's (default: {DEFAULT_MODEL}, or the --domain's own)")


def _embedded_name(value: str | Path | None) -> str | None:
    """The embedded model `--model VALUE` names (None: the default), or None for a path:
    a name counts only when no directory of that name exists here. A shipped domain's name
    (`--model workbench`) names the model it ships in its folder."""
    if value is None:
        return DEFAULT_MODEL
    if Path(value).exists():
        return None
    return str(value) if str(value) in EMBEDDED_MODELS or _domain_model(str(value)) else None


def _domain_model(name: str) -> Path | None:
    from dialog_agent.domains.model_dir import shipped_model_dir

    return shipped_model_dir(name)


def nlu_model_dir(value: str | Path | None = None) -> Path:
    """The model directory `--model VALUE` means: None is the default embedded model, an
    embedded model's name (when no such directory exists here) is that model, a shipped
    domain's name the model in its folder, else a path."""
    name = _embedded_name(value)
    if name is None:
        return Path(value)
    return EMBEDDED_MODELS[name] if name in EMBEDDED_MODELS else _domain_model(name)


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
