"""The scene as a picture: the photo (or a drawn table) with every object's id and the
pointing drawn on it (issue 13 item 7).

Why: the chat's table lists boxes as numbers; a user who sees "#4 cup" drawn on the green
cup, and a line from the hand to what the robot thinks is pointed at, can check the robot's
view at a glance. Pure drawing (PIL), no terminal: `scene_picture` returns an image and
`write_picture` a PNG; dialog_agent/chat/terminal_image.py shows it inline. The picture is
at most MAX_SIDE pixels on each side (a box of 1e308 or 60,000 pixels would ask for
gigabytes): a larger image is refused with PictureError, boxes beyond the picture are clipped.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from PIL import Image, ImageDraw, ImageFont

from dialog_agent.cache import SeenObject
from dialog_agent.perception.scene_image import MAX_SIDE

POINTED = (255, 210, 0)  # the pointed boxes, the pointing line and the hand
BOX = (255, 255, 255)  # every other box
TAG_BACKGROUND = (24, 24, 24)
CAPTION_BACKGROUND = (0, 0, 0)
NO_POINTING = (200, 200, 200)
POINTED_WIDTH, BOX_WIDTH, LINE_WIDTH = 4, 2, 3
FONT_SIZE = 16
DEFAULT_SIZE = (640, 480)


class PictureError(ValueError):
    """The picture cannot be drawn (an image too large or unreadable); one line."""


@dataclass(frozen=True)
class Snapshot:
    """What the picture shows: the image the boxes refer to (None: draw a table), the
    objects, and the gesture (`pointing` False: none; True with no ids: at nothing)."""

    name: str
    image: Path | None
    objects: tuple[SeenObject, ...]
    pointing: bool
    pointed: tuple[int, ...]


def _font(size: int = FONT_SIZE) -> ImageFont.ImageFont:
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1: one bitmap size
        return ImageFont.load_default()


def _base(snapshot: Snapshot) -> Image.Image:
    if snapshot.image is not None and Path(snapshot.image).is_file():
        with Image.open(snapshot.image) as image:
            if max(image.size) > MAX_SIDE:
                raise PictureError(f"the image {Path(snapshot.image).name} is {image.size[0]}x"
                                   f"{image.size[1]} pixels, more than {MAX_SIDE} on a side")
            return image.convert("RGB")
    from dialog_agent.scenes.draw import draw_table

    width = max([DEFAULT_SIZE[0]] + [_pixel(e.bbox[2]) + 1 for e in snapshot.objects])
    height = max([DEFAULT_SIZE[1]] + [_pixel(e.bbox[3]) + 1 for e in snapshot.objects])
    return draw_table((min(width, MAX_SIDE), min(height, MAX_SIDE)))


def _pixel(value: float, limit: int = MAX_SIDE) -> int:
    """A coordinate as a pixel within 0..limit (nan and 1e308 included)."""
    return int(min(max(value, 0.0), float(limit))) if value == value else 0


def _clipped(entry: SeenObject) -> tuple[int, int, int, int]:
    return tuple(_pixel(v) for v in entry.bbox)  # type: ignore[return-value]


def _centre(entry: SeenObject) -> tuple[float, float]:
    x1, y1, x2, y2 = _clipped(entry)
    return (x1 + x2) / 2, (y1 + y2) / 2


def hand_position(size: tuple[int, int]) -> tuple[float, float]:
    """Where the drawn hand is: the middle of the bottom edge (the user faces the table)."""
    return size[0] / 2, size[1] - 14


def caption(snapshot: Snapshot) -> str:
    if not snapshot.pointing:
        return "no pointing gesture"
    if not snapshot.pointed:
        return "pointing at no object"
    by_id = {e.id: e for e in snapshot.objects}
    return "pointing at: " + ", ".join(
        f"#{i} {by_id[i].label}" if i in by_id else f"#{i}" for i in snapshot.pointed)


def scene_picture(snapshot: Snapshot) -> Image.Image:
    """The picture with boxes, `#id label` tags, the pointing lines and a caption."""
    image = _base(snapshot)
    draw = ImageDraw.Draw(image)
    font = _font()
    pointed = set(snapshot.pointed) if snapshot.pointing else set()
    hand = hand_position(image.size)
    if snapshot.pointing:
        targets = [e for e in snapshot.objects if e.id in pointed]
        for entry in targets:
            draw.line((hand, _centre(entry)), fill=POINTED, width=LINE_WIDTH)
        if not targets:  # a gesture that meets nothing: a short line into empty space
            draw.line((hand, (hand[0], hand[1] - image.size[1] * 0.25)), fill=POINTED,
                      width=LINE_WIDTH)
        radius = 9
        draw.ellipse((hand[0] - radius, hand[1] - radius, hand[0] + radius, hand[1] + radius),
                     fill=POINTED)
    for entry in snapshot.objects:  # non-pointed first, so a pointed box is drawn on top
        if entry.id not in pointed:
            _box(draw, entry, BOX, BOX_WIDTH, font)
    for entry in snapshot.objects:
        if entry.id in pointed:
            _box(draw, entry, POINTED, POINTED_WIDTH, font)
    text = caption(snapshot)
    left, top, right, bottom = draw.textbbox((0, 0), text, font=font)
    draw.rectangle((0, 0, right - left + 12, bottom - top + 10), fill=CAPTION_BACKGROUND)
    draw.text((6 - left, 5 - top), text, font=font,
              fill=POINTED if snapshot.pointing else NO_POINTING)
    return image


def _box(draw: ImageDraw.ImageDraw, entry: SeenObject, colour, width: int, font) -> None:
    x1, y1, x2, y2 = _clipped(entry)
    draw.rectangle((x1, y1, max(x1, x2), max(y1, y2)), outline=colour, width=width)
    tag = f"#{entry.id} {entry.label}"
    left, top, right, bottom = draw.textbbox((0, 0), tag, font=font)
    w, h = right - left + 8, bottom - top + 6
    tx, ty = x1, y1 - h if y1 - h >= 0 else y1  # above the box, or inside at the top
    draw.rectangle((tx, ty, tx + w, ty + h), fill=TAG_BACKGROUND, outline=colour)
    draw.text((tx + 4 - left, ty + 3 - top), tag, font=font, fill=colour)


def write_picture(snapshot: Snapshot, path: str | Path) -> Path:
    """Draw the snapshot and save it as PNG at `path` (its folder is created)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    scene_picture(snapshot).save(path, format="PNG")
    return path


def snapshot_of(name: str, image: Path | str | None, objects: Sequence[SeenObject],
                pointing: bool, pointed: Sequence[int]) -> Snapshot:
    return Snapshot(name=name, image=Path(image) if image else None, objects=tuple(objects),
                    pointing=bool(pointing), pointed=tuple(pointed))
