"""Pictures inside the terminal: which protocol the terminal speaks, and its escape codes.

Three protocols cover the terminals that show images: kitty's graphics protocol (kitty,
Ghostty, Konsole), iTerm2's inline images (iTerm2, WezTerm, VS Code's terminal) and sixel
(foot, mlterm, xterm -ti vt340, Windows Terminal). A terminal cannot be asked reliably
without reading its answer from stdin (which the chat reads lines from), so `detect` goes by
the environment variables terminals set; inside tmux or screen, which drop these codes
unless configured to pass them through, it says "none" and the chat writes a PNG instead.
`--image-protocol` overrides the guess.
"""
from __future__ import annotations

import base64
import io
import re
from typing import Mapping

from PIL import Image

PROTOCOLS = ("kitty", "iterm", "sixel", "none")
CHOICES = ("auto",) + PROTOCOLS
KITTY_CHUNK = 4096  # the protocol's maximum payload per escape code
SIXEL_COLOURS = 64

KITTY_PROGRAMS = ("ghostty",)
ITERM_PROGRAMS = ("iterm.app", "wezterm", "vscode", "mintty")
SIXEL_TERMS = ("foot", "mlterm", "yaft", "contour")


def detect(env: Mapping[str, str], is_tty: bool) -> str:
    """The protocol this terminal most likely shows ("none" when unsure or not a TTY)."""
    if not is_tty:
        return "none"
    term = env.get("TERM", "").lower()
    program = env.get("TERM_PROGRAM", "").lower()
    if env.get("TMUX") or term.startswith(("screen", "tmux")):
        return "none"
    if env.get("KITTY_WINDOW_ID") or term == "xterm-kitty" or program in KITTY_PROGRAMS:
        return "kitty"
    if (program in ITERM_PROGRAMS or env.get("LC_TERMINAL", "").lower() == "iterm2"
            or env.get("ITERM_SESSION_ID")):
        return "iterm"
    if "sixel" in term or term.split("-")[0] in SIXEL_TERMS or env.get("WT_SESSION"):
        return "sixel"
    return "none"


def choose(option: str, env: Mapping[str, str], is_tty: bool) -> str:
    """The protocol for `--image-protocol OPTION` (auto: `detect`)."""
    if option not in CHOICES:
        raise ValueError(f"--image-protocol {option}: expected one of {', '.join(CHOICES)}")
    return detect(env, is_tty) if option == "auto" else option


def png_bytes(image: Image.Image) -> bytes:
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return buffer.getvalue()


def kitty(png: bytes, columns: int | None = None) -> str:
    """kitty graphics protocol: transmit and display a PNG (f=100, a=T), in chunks of at
    most 4096 base64 bytes; every chunk but the last says m=1 (more follows)."""
    data = base64.standard_b64encode(png).decode("ascii")
    chunks = [data[i:i + KITTY_CHUNK] for i in range(0, len(data), KITTY_CHUNK)] or [""]
    size = f",c={columns}" if columns else ""
    out = []
    for n, chunk in enumerate(chunks):
        more = 1 if n < len(chunks) - 1 else 0
        keys = f"f=100,a=T,q=2{size},m={more}" if n == 0 else f"m={more}"
        out.append(f"\x1b_G{keys};{chunk}\x1b\\")
    return "".join(out) + "\n"


def iterm(png: bytes, name: str = "scene.png", columns: int | None = None) -> str:
    """iTerm2 inline image (OSC 1337 File=...;inline=1), terminated by BEL."""
    encoded_name = base64.standard_b64encode(name.encode("utf-8")).decode("ascii")
    width = f";width={columns}" if columns else ""
    data = base64.standard_b64encode(png).decode("ascii")
    return (f"\x1b]1337;File=name={encoded_name};size={len(png)};inline=1"
            f";preserveAspectRatio=1{width}:{data}\x07\n")


def sixel(image: Image.Image, max_width: int = 640) -> str:
    """DEC sixel: the image in at most 64 colours, six pixel rows per band, run-length
    encoded (`!n` repeats)."""
    import numpy as np

    image = image.convert("RGB")
    if image.width > max_width:
        image = image.resize((max_width, round(image.height * max_width / image.width)))
    indexed = image.quantize(colors=SIXEL_COLOURS, dither=Image.Dither.NONE)
    palette = indexed.getpalette()[: 3 * SIXEL_COLOURS]
    width, height = indexed.size
    pixels = np.asarray(indexed, dtype=np.uint8)
    out = [f'\x1bPq"1;1;{width};{height}']
    for index in np.unique(pixels).tolist():
        r, g, b = palette[3 * index: 3 * index + 3]
        out.append(f"#{index};2;{r * 100 // 255};{g * 100 // 255};{b * 100 // 255}")
    weights = (1 << np.arange(6, dtype=np.uint8)).reshape(6, 1)
    for top in range(0, height, 6):
        rows = pixels[top:top + 6]
        band = []
        for index in np.unique(rows).tolist():
            bits = ((rows == index) * weights[: len(rows)]).sum(axis=0).astype(np.uint8)
            band.append(f"#{index}" + _run_length((bits + 63).tobytes().decode("ascii")))
        out.append("$".join(band) + "-")
    out.append("\x1b\\")
    return "".join(out) + "\n"


_REPEAT = re.compile(r"(.)\1{3,}")


def _run_length(text: str) -> str:
    """Sixel repeat introducer: four or more equal characters become `!count` + char."""
    return _REPEAT.sub(lambda m: f"!{len(m.group(0))}{m.group(1)}", text)


def inline(image: Image.Image, protocol: str, columns: int | None = None) -> str:
    """The escape codes that draw `image` in a terminal speaking `protocol` ("" for none)."""
    if protocol == "kitty":
        return kitty(png_bytes(image), columns)
    if protocol == "iterm":
        return iterm(png_bytes(image), columns=columns)
    if protocol == "sixel":
        return sixel(image)
    return ""
