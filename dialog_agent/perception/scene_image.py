"""The image a scene file names, checked the way the chat will use it (issue 19 item 3).

The chat draws the scene's picture on start: a scene naming `/etc/passwd`, a file beside a
folder above (`../../etc/hostname`), a text file, or an image of 100,000 x 100,000 pixels
would crash or stall it there. So an `image` must be a relative path that stays inside the
scene file's folder, a real image PIL can open (PNG, JPEG, ...), and of bounded size; its
pixel size is what the boxes are checked against. The drawn table of a scene without an
image has the same bound (dialog_agent/chat/picture.py).
"""
from __future__ import annotations

import warnings
from pathlib import Path, PurePosixPath, PureWindowsPath

from PIL import Image

MAX_IMAGE_BYTES = 64 << 20  # an image file larger than this is no table photo
MAX_SIDE = 8192  # pixels a scene image (or the drawn table) may have on each side
IMAGE_FORMATS = frozenset({"PNG", "JPEG", "BMP", "GIF", "WEBP", "TIFF", "PPM"})


class SceneImageError(ValueError):
    """The scene's image cannot be used; the message is the problem, without the file name."""


def _is_absolute(name: str) -> bool:
    return PurePosixPath(name).is_absolute() or PureWindowsPath(name).is_absolute() \
        or bool(PureWindowsPath(name).drive) or name.startswith("~")


def image_path(scene_path: Path, name: str) -> Path:
    """The absolute path of `name`, which must stay inside the scene file's folder."""
    if _is_absolute(name):
        raise SceneImageError(f"expected a file name relative to the scene's folder, got the "
                              f"absolute path {name[:80]!r}")
    folder = scene_path.parent.resolve()
    try:
        path = (folder / name).resolve()
    except (OSError, ValueError, RuntimeError) as error:  # a NUL byte, a name too long, a loop
        raise SceneImageError(f"unusable file name {name[:80]!r} ({_reason(error)})") from None
    if not path.is_relative_to(folder):
        raise SceneImageError(f"expected a file inside the scene's folder {folder}, got "
                              f"{name[:80]!r}")
    return path


def image_size(path: Path, shown: str) -> tuple[int, int]:
    """(width, height) of the image at `path`; SceneImageError unless it is a bounded image."""
    try:
        size = path.stat().st_size if path.is_file() else None
    except (OSError, ValueError) as error:
        raise SceneImageError(f"cannot read {shown[:80]!r} ({_reason(error)})") from None
    if size is None:
        raise SceneImageError(f"file {shown[:80]!r} does not exist (looked in {path.parent})")
    if size > MAX_IMAGE_BYTES:
        raise SceneImageError(f"{shown[:80]!r} is {size} bytes, more than an image may be "
                              f"({MAX_IMAGE_BYTES} bytes)")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(path) as image:
                kind, (width, height) = image.format, image.size
                image.verify()
    except Exception as error:  # noqa: BLE001 (PIL raises many kinds for a non-image)
        raise SceneImageError(f"{shown[:80]!r} is not an image PIL can read "
                              f"({type(error).__name__})") from None
    if kind not in IMAGE_FORMATS:
        raise SceneImageError(f"{shown[:80]!r} is a {kind} file; expected one of "
                              f"{', '.join(sorted(IMAGE_FORMATS))}")
    if not (0 < width <= MAX_SIDE and 0 < height <= MAX_SIDE):
        raise SceneImageError(f"{shown[:80]!r} is {width}x{height} pixels; at most "
                              f"{MAX_SIDE}x{MAX_SIDE}")
    return width, height


def _reason(error: Exception) -> str:
    """What went wrong, without the (possibly huge) path an OSError repeats."""
    if isinstance(error, OSError) and error.strerror:
        return error.strerror
    return str(error)[:120] or type(error).__name__
