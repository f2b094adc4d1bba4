"""A stored conversation as lines to read (`you> ...`, `robot> ...`, the pointing).

One place for this rendering: `dialog-agent conversations show` prints it (escaping what a
terminal must not interpret) and the service's `GET /conversations/{id}` returns it as JSON,
so both show the same transcript.
"""
from __future__ import annotations

from typing import Callable

from dialog_agent.dialog.state import PERCEPTION, RESET, SYSTEM_SAID, USER_SAID, ConversationState


def transcript(conversation: ConversationState,
               call_note: Callable[[dict], str] | None = None) -> list[str]:
    """The conversation as lines to read: who said what, and the pointing. `call_note(turn)`
    adds to a robot line what the reader needs beside it (the command line: which object a
    call grounded)."""
    lines = []
    for event in conversation.events:
        data = event.data
        if event.kind == USER_SAID:
            lines.append(f"you> {data.get('text', '')}")
        elif event.kind == SYSTEM_SAID:
            turn = data.get("turn") or {}
            note = call_note(turn) if call_note is not None else ""
            lines.append(f"robot> {turn.get('text', '')}  [{turn.get('kind', '')}]{note}")
        elif event.kind == PERCEPTION:
            if not data.get("pointing"):
                lines.append("(no pointing gesture)")
            else:
                pairs = zip(data.get("ids") or [], data.get("labels") or [])
                named = ", ".join(f"#{i} {label}" for i, label in pairs) or "no object"
                lines.append(f"(pointing at {named})")
        elif event.kind == RESET:
            lines.append("(reset)")
    return lines
