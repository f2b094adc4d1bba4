"""A dialog-manager Turn as the service's JSON (`ReplyOut`, Rasa's REST-channel reply).

The call is the manager's own structure (`ApiCall`, the grounded `SeenObject`), not the
rendered sentence parsed back."""
from __future__ import annotations

from typing import Any

from dialog_agent.cache import SeenObject
from dialog_agent.serve.schemas import CallOut, ObjectOut, RasaReply, ReplyOut
from dialog_agent.dialog.state import Turn


def object_out(entry: SeenObject | None) -> ObjectOut | None:
    if entry is None:
        return None
    return ObjectOut(id=entry.id, label=entry.label, box=list(entry.bbox), score=entry.score)


def call_out(turn: Turn) -> CallOut | None:
    """The API call of one turn with the objects it grounds, or None."""
    if turn.api_call is None:
        return None
    return CallOut(text=turn.api_call.format(), verb=turn.api_call.verb,
                   args=list(turn.api_call.args), grounded=object_out(turn.grounded),
                   other=object_out(turn.second))


def reply_out(turn: Turn) -> ReplyOut:
    call = call_out(turn)
    candidate = object_out(turn.grounded) if call is None else None
    calls = [c for c in (call_out(t) for t in (*turn.before, turn)) if c is not None]
    return ReplyOut(kind=str(turn.kind), text=turn.text, state=str(turn.state), call=call,
                    candidate=candidate, calls=calls, note=turn.note)


def rasa_out(sender: str, turn: Turn) -> list[RasaReply]:
    """Rasa's REST channel answers a list of bot messages; ours is always one."""
    reply = reply_out(turn)
    custom = {"call": reply.call.model_dump() if reply.call else None,
              "calls": [call.model_dump() for call in reply.calls], "note": reply.note,
              "kind": reply.kind, "state": reply.state}
    return [RasaReply(recipient_id=sender, text=reply.text, custom=custom)]


def public(data: Any) -> Any:
    """Stored conversation data as a client may see it: without the server's image paths
    (`image` of each object), which say nothing to a robot and show the server's files."""
    if isinstance(data, dict):
        return {k: public(v) for k, v in data.items() if k != "image"}
    if isinstance(data, list):
        return [public(v) for v in data]
    return data
