"""Where the project finds files that do not live inside the package."""
from __future__ import annotations

import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]


def shared_dir() -> Path:
    """`../shared` beside the checkout (DIALOG_AGENT_SHARED overrides it)."""
    override = os.environ.get("DIALOG_AGENT_SHARED")
    return Path(override) if override else REPO_ROOT.parent / "shared"


def epic_dir() -> Path:
    """The EPIC-KITCHENS-100 narrations and class tables."""
    return shared_dir() / "data" / "epic-kitchens-100"


EMBEDDED_NLU_DIR = Path(__file__).resolve().parent / "embedded" / "nlu"
# The MiniLM-encoder NLU (selectable by directory; needs the `encoder` extra).
EMBEDDED_MINILM_NLU_DIR = Path(__file__).resolve().parent / "embedded" / "nlu_minilm"
