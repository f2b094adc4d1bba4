"""What the manager may see in a served conversation: a demo scene, or what the robot sent.

A client names a demo scene by name only (never a file path: a client must not make the
server read its files). `ConversationView` is the perception provider the manager gets for
one request: it reports no news by itself (updates come in through `perceive`), and its
visible objects are the scene's, or for a robot the objects of its last update.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Callable, Sequence

from dialog_agent.cache import CacheEntry
from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.scene_file import Scene, load_scene
from dialog_agent.scenes import demo_scene_path, list_demo_scenes


@lru_cache(maxsize=None)
def demo_scene(name: str) -> Scene:
    """The shipped scene `name`; ValueError listing the known ones."""
    if name not in list_demo_scenes():
        raise ValueError(f"unknown demo scene {name[:60]!r} (known: {', '.join(list_demo_scenes())})")
    return load_scene(demo_scene_path(name))


class ConversationView:
    """A `PerceptionProvider` whose objects come from `objects()` (a scene, or the robot's
    last update read at call time) and whose `poll` never has news."""

    def __init__(self, objects: Callable[[], Sequence[CacheEntry]], image: str | None) -> None:
        self._objects = objects
        self._image = image

    def objects(self) -> Sequence[CacheEntry]:
        return self._objects()

    def image_path(self) -> str | None:
        return self._image

    def poll(self, now: float) -> PointingUpdate | None:
        return None
