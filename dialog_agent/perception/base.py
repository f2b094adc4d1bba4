"""The interface every perception provider implements (DESIGN §4).

A provider knows the scene (all visible objects) and reports pointing updates. The dialog
manager polls it with the current time; scripted providers use that to replay a timeline,
the video provider to read frames.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, Sequence

from dialog_agent.cache import SeenObject


@dataclass(frozen=True)
class PointingUpdate:
    """What perception reports at time `at`: was pointing recognised, and at which objects."""

    at: float
    pointing: bool
    candidates: tuple[SeenObject, ...]


class PerceptionProvider(Protocol):
    """Implemented by SceneFileProvider, TimelineProvider and the video provider."""

    def objects(self) -> Sequence[SeenObject]:
        """Every object currently visible (the scene), pointed at or not."""
        ...

    def poll(self, now: float) -> PointingUpdate | None:
        """The newest pointing update at or before `now` not yet returned, or None."""
        ...

    def image_path(self) -> str | None:
        """The image the boxes refer to (for clarifier crops), if there is one."""
        ...
