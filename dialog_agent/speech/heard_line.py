"""How a front end tells words the recognizer heard but is not sure of: one sentence of
prompts/speech.yaml, the words and the confidence to two places, the same in the chat and
in `transcribe`."""
from __future__ import annotations


def unsure_heard(text: str, confidence: float) -> str:
    """'heard "..." (not sure: confidence 0.04)'."""
    import prompts

    return prompts.sentence("speech", "unsure_heard", text=text, confidence=f"{confidence:.2f}")
