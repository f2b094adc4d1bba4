"""Paint demo scenes: a wooden table top seen from the front with simple object shapes.

The clarifiers need real pixels to look at ("the green one", "the bigger bowl"), so every
shape is drawn inside its box in one clear body colour; details (stems, handles, screens)
stay small so that the body colour is the dominant one in the crop. Everything is flat
colour, which keeps the PNGs small and the pictures deterministic.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from PIL import Image, ImageDraw

Box = tuple[int, int, int, int]
RGB = tuple[int, int, int]

TABLE = (176, 132, 88)  # warm wood; far from every object colour used below
TABLE_GRAIN = (164, 121, 79)
TABLE_EDGE = (120, 84, 52)

# The body colour of each colour name (clear, saturated, unambiguous).
PALETTE: dict[str, RGB] = {
    "red": (210, 30, 35),
    "green": (40, 160, 60),
    "blue": (40, 90, 200),
    "yellow": (245, 215, 40),
    "orange": (245, 140, 20),
    "white": (245, 245, 240),
    "grey": (160, 165, 170),
    "black": (30, 30, 34),
    "purple": (130, 60, 170),
    "pink": (240, 130, 180),
    "brown": (110, 70, 35),
}


@dataclass(frozen=True)
class SceneObject:
    """One object to paint: its id, COCO label, box (pixels) and body colour name."""

    id: int
    label: str
    bbox: Box
    colour: str
    extra: dict = field(default_factory=dict)


def _shade(colour: RGB, factor: float) -> RGB:
    return tuple(max(0, min(255, int(c * factor))) for c in colour)  # type: ignore[return-value]


def _apple(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    draw.ellipse((x1, y1 + h * 0.15, x2, y2), fill=body)
    draw.line((x1 + w * 0.5, y1 + h * 0.22, x1 + w * 0.55, y1), fill=PALETTE["brown"], width=3)
    draw.ellipse((x1 + w * 0.56, y1 + h * 0.02, x1 + w * 0.8, y1 + h * 0.14), fill=PALETTE["green"])


def _orange(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    draw.ellipse(box, fill=body)
    draw.ellipse((x1 + w * 0.45, y1 + h * 0.06, x1 + w * 0.55, y1 + h * 0.14), fill=(60, 110, 40))


def _banana(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    h = y2 - y1
    thickness = max(4, int(h * 0.55))
    # The lower band of an ellipse twice as high as the box: a crescent lying on the table.
    draw.arc((x1, y1 - h, x2, y2), start=15, end=165, fill=body, width=thickness)
    tip = max(3, thickness // 3)
    draw.ellipse((x1 + 2, y1 + h * 0.05, x1 + 2 + tip, y1 + h * 0.05 + tip), fill=PALETTE["brown"])


def _cup(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    body_right = x1 + w * 0.75
    inset = w * 0.06
    draw.polygon([(x1, y1 + h * 0.06), (body_right, y1 + h * 0.06),
                  (body_right - inset, y2), (x1 + inset, y2)], fill=body)
    handle = (x1 + w * 0.6, y1 + h * 0.25, x2, y1 + h * 0.75)
    draw.arc(handle, start=-90, end=90, fill=body, width=max(3, int(w * 0.08)))
    draw.ellipse((x1, y1, body_right, y1 + h * 0.14), fill=_shade(body, 0.7))


def _bowl(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    h = y2 - y1
    rim = h * 0.3
    draw.pieslice((x1, y1 - (h - rim) + rim / 2, x2, y2), start=0, end=180, fill=body)
    draw.ellipse((x1, y1, x2, y1 + rim), fill=body)
    inner = (x1 + (x2 - x1) * 0.06, y1 + rim * 0.2, x2 - (x2 - x1) * 0.06, y1 + rim * 0.85)
    draw.ellipse(inner, fill=_shade(body, 0.85))


def _knife(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    split = x1 + w * 0.65
    draw.polygon([(x1, y2), (split, y1), (split, y2)], fill=body)
    draw.rectangle((split, y1 + h * 0.35, x2, y2), fill=PALETTE["black"])


def _fork(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    head = x1 + w * 0.3
    draw.rectangle((head, y1 + h * 0.35, x2, y1 + h * 0.65), fill=body)
    draw.rectangle((head - w * 0.04, y1, head + w * 0.02, y2), fill=body)
    for k in range(4):
        y = y1 + h * k / 3.0
        draw.rectangle((x1, y - h * 0.06, head, y + h * 0.06), fill=body)


def _spoon(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    draw.ellipse((x1, y1, x1 + w * 0.35, y2), fill=body)
    draw.rectangle((x1 + w * 0.3, y1 + h * 0.38, x2, y1 + h * 0.62), fill=body)


def _bottle(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    draw.rounded_rectangle((x1, y1 + h * 0.35, x2, y2), radius=max(2, int(w * 0.2)), fill=body)
    draw.polygon([(x1 + w * 0.1, y1 + h * 0.4), (x1 + w * 0.35, y1 + h * 0.15),
                  (x1 + w * 0.65, y1 + h * 0.15), (x2 - w * 0.1, y1 + h * 0.4)], fill=body)
    draw.rectangle((x1 + w * 0.35, y1 + h * 0.06, x1 + w * 0.65, y1 + h * 0.2), fill=body)
    draw.rectangle((x1 + w * 0.32, y1, x1 + w * 0.68, y1 + h * 0.07), fill=PALETTE["black"])


def _wine_glass(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    draw.pieslice((x1, y1 - h * 0.5, x2, y1 + h * 0.5), start=0, end=180, fill=body)
    draw.rectangle((x1 + w * 0.45, y1 + h * 0.5, x1 + w * 0.55, y2 - h * 0.06), fill=body)
    draw.ellipse((x1 + w * 0.15, y2 - h * 0.1, x2 - w * 0.15, y2), fill=body)


def _cell_phone(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    draw.rounded_rectangle(box, radius=max(2, int(w * 0.15)), fill=body)
    draw.rectangle((x1 + w * 0.12, y1 + h * 0.1, x2 - w * 0.12, y2 - h * 0.14), fill=_shade(body, 1.4))


def _laptop(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    hinge = y1 + h * 0.7
    draw.rectangle((x1 + w * 0.08, y1, x2 - w * 0.08, hinge), fill=body)
    draw.rectangle((x1 + w * 0.14, y1 + h * 0.08, x2 - w * 0.14, hinge - h * 0.08), fill=_shade(body, 0.8))
    draw.polygon([(x1 + w * 0.08, hinge), (x2 - w * 0.08, hinge), (x2, y2), (x1, y2)], fill=body)


def _book(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    h = y2 - y1
    draw.rectangle(box, fill=body)
    draw.rectangle((x1 + 3, y2 - h * 0.18, x2, y2 - 2), fill=PALETTE["white"])


def _scissors(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    ring = max(3, int(h * 0.16))
    draw.ellipse((x1, y1, x1 + w * 0.4, y1 + h * 0.48), outline=body, width=ring)
    draw.ellipse((x1, y1 + h * 0.52, x1 + w * 0.4, y2), outline=body, width=ring)
    blade = PALETTE["grey"]
    draw.line((x1 + w * 0.38, y1 + h * 0.3, x2, y1 + h * 0.55), fill=blade, width=max(2, int(h * 0.08)))
    draw.line((x1 + w * 0.38, y1 + h * 0.7, x2, y1 + h * 0.45), fill=blade, width=max(2, int(h * 0.08)))


def _mouse(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    x1, y1, x2, y2 = box
    w, h = x2 - x1, y2 - y1
    draw.ellipse(box, fill=body)
    draw.line((x1 + w * 0.5, y1 + 1, x1 + w * 0.5, y1 + h * 0.4), fill=_shade(body, 0.6), width=2)


def _plain(draw: ImageDraw.ImageDraw, box: Box, body: RGB) -> None:
    draw.rounded_rectangle(box, radius=6, fill=body)


PAINTERS: dict[str, Callable[[ImageDraw.ImageDraw, Box, RGB], None]] = {
    "apple": _apple, "orange": _orange, "banana": _banana, "cup": _cup, "bowl": _bowl,
    "knife": _knife, "fork": _fork, "spoon": _spoon, "bottle": _bottle,
    "wine glass": _wine_glass, "cell phone": _cell_phone, "laptop": _laptop, "book": _book,
    "scissors": _scissors, "mouse": _mouse,
}


def draw_table(size: tuple[int, int]) -> Image.Image:
    """An empty wooden table top filling the picture, with faint grain and a front edge."""
    width, height = size
    image = Image.new("RGB", size, TABLE)
    draw = ImageDraw.Draw(image)
    for y in range(17, height - 24, 37):
        draw.line((0, y, width, y + 6), fill=TABLE_GRAIN, width=2)
    draw.rectangle((0, height - 18, width, height), fill=TABLE_EDGE)
    return image


def render_scene(objects: list[SceneObject], size: tuple[int, int] = (640, 480)) -> Image.Image:
    """The table with every object painted inside its box (unknown labels: a rounded block)."""
    image = draw_table(size)
    draw = ImageDraw.Draw(image)
    for obj in objects:
        painter = PAINTERS.get(obj.label, _plain)
        painter(draw, obj.bbox, PALETTE[obj.colour])
    return image
