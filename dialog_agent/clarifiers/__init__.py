"""Clarifiers: filter pointing candidates by a clarification utterance ("the green one").

`make_clarifier` is the one place that picks one: the attribute clarifier (no weights, the
embedded default) or CLIP when its weights are available locally. Asking for CLIP without
usable weights is not an error: the attribute clarifier takes over, and says why in
`fallback_reason` / `warnings` (and in the log), so the chat can show it.
"""
from __future__ import annotations

import logging
from enum import Enum

from dialog_agent.clarifiers.base import Clarifier, ClarifierResult

log = logging.getLogger(__name__)


class ClarifierKind(str, Enum):
    """The clarifiers `make_clarifier` builds."""

    ATTRIBUTE = "attribute"  # colours, positions, sizes, order, labels; no weights
    CLIP = "clip"  # open_clip image-text similarity, when its weights are local


CLARIFIER_KINDS = tuple(kind.value for kind in ClarifierKind)


def make_clarifier(kind: str = ClarifierKind.ATTRIBUTE.value, clip_model: str | None = None,
                   clip_pretrained: str | None = None, clip_checkpoint: str | None = None,
                   threshold: float | None = None, cache_dir: str | None = None,
                   domain=None, **clip_options) -> Clarifier:
    """A clarifier of the given kind.

    kind="clip": `clip_model` is an open_clip model name (default ViT-B-32), a JSON model
    config file, or "local-dir:FOLDER"; `clip_checkpoint` a local weights file (safetensors
    preferred), `clip_pretrained` an open_clip tag found in the local cache (default
    "openai") or a file; `threshold` the softmax probability a candidate needs (see clip.py).
    The attribute clarifier has no threshold: its constraints hold or not; it reads the
    labels and group words of `domain` (None: the kitchen)."""
    from dialog_agent.clarifiers.attribute import AttributeClarifier

    lexicon = domain.lexicon if domain is not None else None
    if kind == ClarifierKind.ATTRIBUTE:
        return AttributeClarifier(lexicon=lexicon)
    if kind != ClarifierKind.CLIP:
        raise ValueError(f"clarifier: expected one of {', '.join(CLARIFIER_KINDS)}, got {kind!r}")
    from dialog_agent.clarifiers.clip import DEFAULT_MODEL, ClipClarifier, ClipWeightsMissing

    try:
        return ClipClarifier.from_pretrained(
            clip_model or DEFAULT_MODEL, clip_pretrained, clip_checkpoint, cache_dir,
            threshold=threshold, fallback=AttributeClarifier(lexicon=lexicon), **clip_options,
        )
    except ClipWeightsMissing as error:
        reason = f"CLIP unavailable ({error}); using the attribute clarifier"
        log.info(reason)  # the caller shows fallback_reason; a warning here printed it twice
        return AttributeClarifier(fallback_reason=reason, lexicon=lexicon)


__all__ = ["CLARIFIER_KINDS", "ClarifierKind", "Clarifier", "ClarifierResult", "make_clarifier"]
