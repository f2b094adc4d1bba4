"""Where a conversation was held: its scene and the dialog settings, kept as `session`
events in its own log.

Why: a stored conversation is only a list of utterances, gestures and replies; to replay it
as a story (`conversations export --stories`) the scene and settings must be known, and a
chat that resumes it in another scene must be able to say so.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from dialog_agent.dialog.state import ConversationState, EventKind


@dataclass(frozen=True)
class HeldIn:
    """A scene (a demo scene name, or a scene file's absolute path), the settings, and the
    domain (`domains.domain_reference`: None for the default one, so a kitchen conversation's
    record is what it was before domains)."""

    scene: str
    max_rounds: int
    confirm: bool
    pointing_window_s: float
    clarifier: str | None = None  # "attribute" or "clip" (a ClarifierKind value)
    domain: str | None = None  # a shipped domain's name or a domain file's path; None: the default

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        if data["domain"] is None:
            del data["domain"]
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "HeldIn":
        clarifier, domain = data.get("clarifier"), data.get("domain")
        return cls(scene=str(data["scene"]), max_rounds=int(data["max_rounds"]),
                   confirm=bool(data["confirm"]),
                   pointing_window_s=float(data["pointing_window_s"]),
                   clarifier=str(clarifier) if clarifier is not None else None,
                   domain=str(domain) if domain is not None else None)


def scene_reference(path: str | Path, domain: Any = None) -> str:
    """How a record names a scene file: a shipped demo scene of `domain` (None: the
    kitchen) by its name (the same on every machine), any other file by its absolute path."""
    from dialog_agent.scenes import SCENES_DIR, domain_scene_path

    resolved = Path(path).expanduser().resolve()
    own = domain_scene_path(domain, resolved.stem) if domain is not None else None
    if resolved.suffix == ".json" and (resolved.parent == SCENES_DIR if own is None
                                       else own.resolve() == resolved):
        return resolved.stem
    return str(resolved)


def held_in(conv: ConversationState) -> list[HeldIn]:
    """Every scene record of the conversation, oldest first (empty when none was kept)."""
    found = []
    for event in conv.events:
        if event.kind == EventKind.SESSION:
            try:
                found.append(HeldIn.from_dict(event.data))
            except (KeyError, TypeError, ValueError):
                continue  # a record from another version: not one to rely on
    return found
