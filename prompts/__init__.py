"""Every sentence the system says, kept as data (YAML files beside this module).

Code asks for a sentence by key (`sentence("responses", "which_one_class", A="cup")`) so that
wording can change without touching logic, and tests can check the exact DESIGN §3 strings.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

PROMPTS_DIR = Path(__file__).resolve().parent


@lru_cache(maxsize=None)
def load(name: str) -> dict[str, Any]:
    """Load `prompts/<name>.yaml`; its top-level key `name` holds the sentences."""
    path = PROMPTS_DIR / f"{name}.yaml"
    if not path.is_file():
        raise FileNotFoundError(f"prompt file {path} does not exist")
    with path.open(encoding="utf-8") as handle:
        data = yaml.safe_load(handle) or {}
    if name not in data or not isinstance(data[name], dict):
        raise ValueError(f"prompt file {path} must hold a mapping under the key '{name}'")
    return data[name]


def sentence(name: str, key: str, **fields: str) -> str:
    """Return the sentence `key` of `prompts/<name>.yaml`, with `{placeholders}` filled in."""
    table = load(name)
    if key not in table:
        raise KeyError(f"prompts/{name}.yaml has no sentence '{key}'")
    return str(table[key]).format(**fields)
