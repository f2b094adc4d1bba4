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


def nlu_model_dir(value: str | Path | None = None) -> Path:
    """The model directory `--model VALUE` means: None is the default embedded model, an
    embedded model's name (when no such directory exists here) is that model, else a path."""
    if value is None:
        return EMBEDDED_MODELS[DEFAULT_MODEL]
    if str(value) in EMBEDDED_MODELS and not Path(value).exists():
        return EMBEDDED_MODELS[str(value)]
    return Path(value)


def model_name(value: str | Path | None = None) -> str:
    """How to name the model in messages: 'embedded minilm model' or the path given."""
    if value is None or (str(value) in EMBEDDED_MODELS and not Path(value).exists()):
        return f"embedded {value or DEFAULT_MODEL} model"
    return str(value)


def epic_dir() -> Path:
    """The EPIC-KITCHENS-100 narrations and class tables shipped as package data
    (CC BY-NC 4.0, see its LICENSE.txt); `data generate --epic-dir` reads another copy."""
    return PACKAGE_DIR / "data" / "epic"
