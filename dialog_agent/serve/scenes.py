"""What the manager may see in a served conversation: a demo scene, or what the robot sent.

A client names a demo scene by name only (never a file path: a client must not make the
server read its files). `ConversationView` is the perception provider the manager gets for
one request: it reports no news by itself (updates come in through `perceive`), and its
visible objects are the scene's, or for a robot the objects of its last update.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Any, Sequence

from dialog_agent.cache import SeenObject
from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.scene_file import Scene, load_scene
from dialog_agent.scenes import demo_scene_path, list_demo_scenes
from dialog_agent.dialog.state import ConversationState


@lru_cache(maxsize=None)
def demo_scene(name: str, domain: Any = None) -> Scene:
    """The shipped scene `name` (of the served domain; None: the kitchen's); ValueError
    listing the known ones."""
    known = list_demo_scenes(domain)
    if name not in known:
        raise ValueError(f"unknown demo scene {name[:60]!r} (known: {', '.join(known)})")
    return load_scene(demo_scene_path(name, domain), domain)


class ConversationView:
    """A `PerceptionProvider` for one request's manager: the objects of `scene` when set,
    else those of the conversation's last update; `poll` never has news."""

    def __init__(self, domain: Any = None) -> None:
        self.domain = domain
        self.scene: str | None = None
        self.conversation: ConversationState | None = None

    def objects(self) -> Sequence[SeenObject]:
        if self.scene is not None:
            return demo_scene(self.scene, self.domain).objects
        return list(self.conversation.gesture.entries) if self.conversation else []

    def image_path(self) -> str | None:
        image = demo_scene(self.scene, self.domain).image if self.scene is not None else None
        return str(image) if image else None

    def poll(self, now: float) -> PointingUpdate | None:
        return None
