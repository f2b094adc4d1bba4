"""What perception sees (DESIGN §4): every object (`SeenObject`) and the pointing cache.

A `SeenObject` is any object the robot sees, pointed at or not (`objects()` of a provider,
the candidates of a gesture). The pointing cache holds the candidates of the last gesture:
the perception provider writes them, the clarifier filters them, the NLU reads their
labels. Both are plain data so that conversations can be saved and replayed.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from typing import Any, Iterable


@dataclass(frozen=True)
class SeenObject:
    """One object the robot sees: its box, its label and how likely it is the pointed one."""

    id: int
    label: str
    bbox: tuple[float, float, float, float]  # x1, y1, x2, y2 in image pixels
    score: float = 1.0  # 0..1: pointing likelihood of this candidate
    last_seen: float = 0.0  # seconds, on the provider's clock
    image: str | None = None  # path of the frame/scene image the box refers to
    attributes: dict[str, Any] = field(default_factory=dict)  # e.g. {"colour": "red"}

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["bbox"] = list(self.bbox)
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "SeenObject":
        bbox = tuple(float(v) for v in data["bbox"])
        if len(bbox) != 4:
            raise ValueError(f"bbox must have 4 numbers (x1, y1, x2, y2), got {data['bbox']!r}")
        return cls(
            id=int(data["id"]),
            label=str(data["label"]),
            bbox=bbox,  # type: ignore[arg-type]
            score=float(data.get("score", 1.0)),
            last_seen=float(data.get("last_seen", 0.0)),
            image=data.get("image"),
            attributes=dict(data.get("attributes") or {}),
        )


@dataclass
class PointingCache:
    """The candidates of the latest pointing gesture, in order; `pointing` says whether a
    gesture was recognised at all (the NLU's `p`)."""

    pointing: bool = False
    entries: list[SeenObject] = field(default_factory=list)
    updated_at: float = 0.0

    @property
    def labels(self) -> list[str]:
        return [entry.label for entry in self.entries]

    def update(self, entries: Iterable[SeenObject], pointing: bool, at: float) -> None:
        self.entries = list(entries)
        self.pointing = pointing
        self.updated_at = at

    def keep(self, ids: Iterable[int]) -> None:
        """Keep only the entries whose id is listed (what a clarifier decided)."""
        wanted = set(ids)
        self.entries = [entry for entry in self.entries if entry.id in wanted]

    def copy(self) -> "PointingCache":
        return replace(self, entries=list(self.entries))

    def to_dict(self) -> dict[str, Any]:
        return {
            "pointing": self.pointing,
            "updated_at": self.updated_at,
            "entries": [entry.to_dict() for entry in self.entries],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "PointingCache":
        return cls(
            pointing=bool(data.get("pointing", False)),
            entries=[SeenObject.from_dict(e) for e in data.get("entries", [])],
            updated_at=float(data.get("updated_at", 0.0)),
        )
