"""Scripted perception: pointing updates at fixed times, for tests and dialog stories.

A timeline replays "at t=4.5 s the user points at objects 2 and 5" exactly, against the
manager's injectable clock, so the 3-second window after a question can be tested without
waiting and without a camera.
"""
from __future__ import annotations

import bisect
from dataclasses import replace
from pathlib import Path
from typing import Iterable, Sequence, Union

from dialog_agent.cache import SeenObject
from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.scene_file import Scene, load_scene

# An event: a ready PointingUpdate, or (at, ids) / (at, ids, pointing).
TimelineEvent = Union[PointingUpdate, tuple]


class TimelineProvider:
    """A fixed set of objects plus pointing updates at given times (seconds, manager clock)."""

    def __init__(
        self,
        objects: Sequence[SeenObject],
        events: Iterable[TimelineEvent] = (),
        image: str | None = None,
    ) -> None:
        self._objects = tuple(objects)
        by_id = {entry.id for entry in self._objects}
        if len(by_id) != len(self._objects):
            raise ValueError("timeline objects must have unique ids")
        self._image = image
        self._events: list[PointingUpdate] = []
        self._next = 0  # index of the first event not yet returned
        for event in events:
            self.add(event) if isinstance(event, PointingUpdate) else self.add(*event)

    @classmethod
    def from_scene(
        cls, scene: Scene | str | Path, events: Iterable[TimelineEvent] = (),
        *, initial_at: float | None = 0.0,
    ) -> "TimelineProvider":
        """The scene's objects; its own pointing becomes the first event (at `initial_at`,
        None to leave it out), followed by `events`."""
        scene = scene if isinstance(scene, Scene) else load_scene(scene)
        provider = cls(scene.objects, image=str(scene.image) if scene.image else None)
        if initial_at is not None:
            provider.add(initial_at, scene.pointed, scene.pointing)
        for event in events:
            provider.add(event) if isinstance(event, PointingUpdate) else provider.add(*event)
        return provider

    def add(
        self, at: float | PointingUpdate, ids: Iterable[int] = (), pointing: bool | None = None
    ) -> PointingUpdate:
        """Schedule a gesture at objects `ids` at time `at` (pointing defaults to "any ids").
        ValueError on an unknown id or on an event earlier than one already returned."""
        if isinstance(at, PointingUpdate):
            update = at
        else:
            ids = list(ids)
            known = {entry.id: entry for entry in self._objects}
            unknown = [i for i in ids if i not in known]
            if unknown:
                valid = ", ".join(str(i) for i in known) or "none"
                raise ValueError(f"timeline event at {at} s: no object with id "
                                 f"{', '.join(map(str, unknown))} (valid ids: {valid})")
            candidates = tuple(replace(known[i], last_seen=float(at)) for i in ids)
            update = PointingUpdate(at=float(at), pointing=bool(ids) if pointing is None
                                    else bool(pointing), candidates=candidates)
        times = [event.at for event in self._events]
        position = bisect.bisect_right(times, update.at)
        if position < self._next:
            raise ValueError(f"timeline event at {update.at} s is earlier than an update "
                             "already reported")
        self._events.insert(position, update)
        return update

    def objects(self) -> Sequence[SeenObject]:
        return self._objects

    def image_path(self) -> str | None:
        return self._image

    def poll(self, now: float) -> PointingUpdate | None:
        """The newest event at or before `now` not yet returned; older ones are skipped."""
        newest = None
        while self._next < len(self._events) and self._events[self._next].at <= now:
            newest = self._events[self._next]
            self._next += 1
        return newest

    def pending(self) -> list[PointingUpdate]:
        """Events not reported yet (for story runners that want to know what is left)."""
        return list(self._events[self._next:])
