"""The one error every NLU loader raises for a model directory it cannot use."""
from __future__ import annotations


class CheckpointError(ValueError):
    """A model directory that is missing, incomplete, or not an NLU checkpoint."""
