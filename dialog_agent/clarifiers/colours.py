"""Colour names from pixels: which basic colour is an object's crop?

The attribute clarifier answers "the green one" without weights, so it needs a colour name
per candidate. The object's box also contains table; we estimate the background from a ring
of pixels just outside the box and keep the pixels inside that differ from it clearly.
Each remaining pixel gets one of eleven basic colour names (HSV thresholds) and the crop's
colour profile is the share of each name.
"""
from __future__ import annotations

from collections import OrderedDict
from pathlib import Path
from typing import Sequence

import numpy as np
from PIL import Image

BASIC_COLOURS: tuple[str, ...] = (
    "red", "orange", "yellow", "green", "blue", "purple", "pink", "brown", "black",
    "white", "grey",
)

# Words a user may say for a basic colour.
COLOUR_WORDS: dict[str, str] = {name: name for name in BASIC_COLOURS}
COLOUR_WORDS.update({
    "reddish": "red", "crimson": "red", "scarlet": "red", "maroon": "red",
    "orangey": "orange", "orangish": "orange",
    "yellowish": "yellow", "gold": "yellow", "golden": "yellow", "lemon": "yellow",
    "greenish": "green", "lime": "green", "olive": "green",
    "bluish": "blue", "navy": "blue", "cyan": "blue", "turquoise": "blue", "teal": "blue",
    "purple": "purple", "violet": "purple", "lilac": "purple", "lavender": "purple",
    "magenta": "pink", "rose": "pink", "pinkish": "pink",
    "brownish": "brown", "beige": "brown", "tan": "brown", "wooden": "brown",
    "dark": "black", "blackish": "black",
    "cream": "white", "ivory": "white",
    "gray": "grey", "greyish": "grey", "grayish": "grey", "silver": "grey", "metal": "grey",
    "metallic": "grey", "steel": "grey",
})
COLOUR_WORDS.pop("dark")  # "dark" qualifies a colour more often than it names black

BACKGROUND_DISTANCE = 45.0  # RGB distance from the background that makes a pixel "object"
MAX_SIDE = 64  # crops are shrunk to this many pixels per side before counting


def colour_names_of(rgb: np.ndarray) -> np.ndarray:
    """The basic colour name index (into BASIC_COLOURS) of each pixel of an (N, 3) array."""
    rgb = rgb.astype(np.float32) / 255.0
    r, g, b = rgb[:, 0], rgb[:, 1], rgb[:, 2]
    v = rgb.max(axis=1)
    c = v - rgb.min(axis=1)
    s = np.where(v > 0, c / np.maximum(v, 1e-6), 0.0)
    safe_c = np.maximum(c, 1e-6)
    h = np.where(
        v == r, ((g - b) / safe_c) % 6, np.where(v == g, (b - r) / safe_c + 2, (r - g) / safe_c + 4)
    ) * 60.0
    names = np.full(len(rgb), BASIC_COLOURS.index("grey"), dtype=np.int64)
    idx = BASIC_COLOURS.index
    chromatic = (s >= 0.2) & (v >= 0.22)
    hue_name = np.select(
        [(h < 12) | (h >= 340), h < 40, h < 70, h < 165, h < 255, h < 290],
        [idx("red"), idx("orange"), idx("yellow"), idx("green"), idx("blue"), idx("purple")],
        default=idx("pink"),
    )
    # Dark or dull orange is brown; pale red is pink; dark pink is purple.
    hue_name = np.where((hue_name == idx("orange")) & ((v < 0.55) | ((s < 0.6) & (v < 0.75))),
                        idx("brown"), hue_name)
    hue_name = np.where((hue_name == idx("red")) & (s < 0.5) & (v > 0.7), idx("pink"), hue_name)
    hue_name = np.where((hue_name == idx("pink")) & (v < 0.5), idx("purple"), hue_name)
    names = np.where(chromatic, hue_name, names)
    names = np.where(~chromatic & (v > 0.78), idx("white"), names)
    names = np.where(v < 0.22, idx("black"), names)
    return names


def _ring_median(pixels: np.ndarray, box: tuple[int, int, int, int], margin: int) -> np.ndarray:
    """Median colour of the pixels in a band `margin` wide around the box (the background)."""
    height, width = pixels.shape[:2]
    x1, y1, x2, y2 = box
    ox1, oy1 = max(0, x1 - margin), max(0, y1 - margin)
    ox2, oy2 = min(width, x2 + margin), min(height, y2 + margin)
    outer = pixels[oy1:oy2, ox1:ox2]
    mask = np.ones(outer.shape[:2], dtype=bool)
    mask[y1 - oy1:y2 - oy1, x1 - ox1:x2 - ox1] = False
    ring = outer[mask]
    if len(ring) == 0:  # the box fills the picture: its own border is the best guess
        crop = pixels[y1:y2, x1:x2]
        ring = np.concatenate([crop[0], crop[-1], crop[:, 0], crop[:, -1]])
    return np.median(ring.reshape(-1, 3), axis=0)


def colour_profile(image: Image.Image, bbox: Sequence[float]) -> dict[str, float]:
    """Share of each basic colour among the object pixels of the box (sums to 1; empty for a
    box outside the picture)."""
    width, height = image.size
    x1, y1, x2, y2 = (int(round(float(v))) for v in bbox)
    x1, x2 = max(0, min(x1, x2)), min(width, max(x1, x2))
    y1, y2 = max(0, min(y1, y2)), min(height, max(y1, y2))
    if x2 - x1 < 1 or y2 - y1 < 1:
        return {}
    # Shrink the region (box + ring) first so that big boxes cost the same as small ones.
    margin = max(3, int(0.12 * min(x2 - x1, y2 - y1)))
    rx1, ry1 = max(0, x1 - margin), max(0, y1 - margin)
    rx2, ry2 = min(width, x2 + margin), min(height, y2 + margin)
    region = image.crop((rx1, ry1, rx2, ry2))
    scale = min(1.0, MAX_SIDE / max(region.size))
    if scale < 1.0:
        region = region.resize(
            (max(1, round(region.width * scale)), max(1, round(region.height * scale))),
            Image.NEAREST,
        )
    pixels = np.asarray(region.convert("RGB"))
    sx, sy = region.width / (rx2 - rx1), region.height / (ry2 - ry1)
    box = (int((x1 - rx1) * sx), int((y1 - ry1) * sy),
           max(int((x1 - rx1) * sx) + 1, int(round((x2 - rx1) * sx))),
           max(int((y1 - ry1) * sy) + 1, int(round((y2 - ry1) * sy))))
    background = _ring_median(pixels, box, max(1, int(margin * sx)))
    inside = pixels[box[1]:box[3], box[0]:box[2]].reshape(-1, 3).astype(np.float32)
    distance = np.linalg.norm(inside - background, axis=1)
    foreground = inside[distance > BACKGROUND_DISTANCE]
    if len(foreground) < max(4, 0.03 * len(inside)):
        foreground = inside  # no clear object pixels: judge the whole crop
    counts = np.bincount(colour_names_of(foreground), minlength=len(BASIC_COLOURS))
    total = counts.sum()
    return {name: float(counts[i] / total) for i, name in enumerate(BASIC_COLOURS) if counts[i]}


def dominant_colour(profile: dict[str, float]) -> str | None:
    return max(profile, key=profile.get) if profile else None


class ImageCache:
    """Keeps the last few decoded pictures (keyed by path and modification time) so that a
    clarification turn does not decode the same scene image again."""

    def __init__(self, size: int = 4) -> None:
        self.size = size
        self._images: OrderedDict[tuple[str, float], Image.Image] = OrderedDict()

    def get(self, path: str | Path) -> tuple[tuple[str, float], Image.Image]:
        """(key, picture): the key (resolved path, modification time) names this version
        of the file, so results computed from it can be cached under it."""
        path = Path(path)
        key = (str(path.resolve()), path.stat().st_mtime)
        if key in self._images:
            self._images.move_to_end(key)
            return key, self._images[key]
        with Image.open(path) as opened:
            image = opened.convert("RGB")
        self._images[key] = image
        while len(self._images) > self.size:
            self._images.popitem(last=False)
        return key, image
