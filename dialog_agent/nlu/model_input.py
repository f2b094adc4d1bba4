"""What a model reads: the normalized source text.

A *normalized* source has canonical separators and the utterance lower-cased: a person
typing "Bring me THAT" means the same as "bring me that", and a lower-cased vocabulary is
smaller and generalises better. Both model kinds read it (the MiniLM NLU its `no-labels`
form).
"""
from __future__ import annotations

from dialog_agent.nlu_io import Source, parse_source

MODEL_INPUTS = ("no-labels", "full")


def normalize_source(text: str, model_input: str = "full") -> str:
    """Canonical, lower-cased `p | o1, o2 | utterance` (raises SourceFormatError)."""
    return encode_source(parse_source(text), model_input)


def encode_source(source: Source, model_input: str = "full") -> str:
    """The model's input text for a parsed source: `p | o1, o2 | utterance`, lower-cased.

    With `model_input="no-labels"` the candidate labels are left out (`p | utterance`): the
    meaning does not depend on them (`decide` uses them afterwards), and a model that never
    sees them cannot copy a distractor label into its output."""
    flag = "yes" if source.pointing else "no"
    if model_input == "no-labels":
        return f"{flag} | {source.utterance.lower()}"
    if model_input != "full":
        raise ValueError(f"unknown model input format {model_input!r} (expected one of {MODEL_INPUTS})")
    return f"{flag} | {', '.join(source.labels)} | {source.utterance.lower()}"
