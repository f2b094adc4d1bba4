"""A clarifier result that explains itself.

The dialog manager only needs `scores` and `kept` (base.ClarifierResult); the chat, the event
log and the stories also want to know what was understood and why nothing was kept, so that
"I don't know" leads to asking again rather than to a silent no-op.
"""
from __future__ import annotations

from dataclasses import dataclass

from dialog_agent.clarifiers.base import ClarifierResult


@dataclass(frozen=True)
class ExplainedResult(ClarifierResult):
    """`understood`: the constraints read from the text (empty: nothing understood);
    `reason`: one sentence for logs and the chat ("colour=green: kept a cup (id 2)")."""

    understood: tuple[str, ...] = ()
    reason: str = ""
