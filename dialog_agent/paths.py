"""Where the project finds the data files it ships inside the package."""
from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
EMBEDDED_NLU_DIR = PACKAGE_DIR / "embedded" / "nlu"
# The MiniLM-encoder NLU (a frozen pretrained encoder + our decoder; needs the `encoder` extra).
EMBEDDED_MINILM_NLU_DIR = PACKAGE_DIR / "embedded" / "nlu_minilm"


def epic_dir() -> Path:
    """The EPIC-KITCHENS-100 narrations and class tables shipped as package data
    (CC BY-NC 4.0, see its LICENSE.txt); `data generate --epic-dir` reads another copy."""
    return PACKAGE_DIR / "data" / "epic"
