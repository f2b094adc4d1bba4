"""The scene picture (issue 13 item 7): ids and pointing drawn on the PNG, the terminal image
protocols (detection and escape codes), and /show in the chat."""
from __future__ import annotations

import base64
import io
import re
import sys

import numpy as np
import pytest
from PIL import Image

from test_chat import make_session

from dialog_agent.chat import terminal_image
from dialog_agent.chat.picture import (BOX, NO_POINTING, POINTED, TAG_BACKGROUND, hand_position,
                                       snapshot_of, write_picture)
from dialog_agent.chat.scene_view import SceneView, attach, file_scene_snapshot
from dialog_agent.perception.scene_file import load_scene
from dialog_agent.scenes import demo_scene_path

KITCHEN = load_scene(demo_scene_path("kitchen_table"))


def picture(tmp_path, pointing=True, pointed=(3,), image=KITCHEN.image):
    path = write_picture(snapshot_of("kitchen_table", image, KITCHEN.objects, pointing, pointed),
                         tmp_path / "scene.png")
    with Image.open(path) as png:
        assert png.format == "PNG"
        return png.convert("RGB")


def count(image: Image.Image, colour) -> int:
    return int(np.all(np.asarray(image) == colour, axis=-1).sum())


def test_the_picture_has_the_photo_size_and_every_box_and_tag_drawn(tmp_path):
    image = picture(tmp_path)
    with Image.open(KITCHEN.image) as photo:
        original = photo.convert("RGB")
    assert image.size == original.size == (640, 480)
    for entry in KITCHEN.objects:
        x1, y1, x2, y2 = (int(v) for v in entry.bbox)
        edge = image.getpixel((x1, (y1 + y2) // 2))
        assert edge == (POINTED if entry.id == 3 else BOX), entry
        tag = image.crop((x1, max(0, y1 - 24), x1 + 40, y1))  # "#id label" above the box
        assert count(tag, TAG_BACKGROUND) > 50, entry
    centre = (int((KITCHEN.object(1).bbox[0] + KITCHEN.object(1).bbox[2]) / 2),
              int((KITCHEN.object(1).bbox[1] + KITCHEN.object(1).bbox[3]) / 2))
    assert image.getpixel(centre) == original.getpixel(centre)  # the object itself stays visible


def test_the_pointing_line_runs_from_the_hand_to_each_pointed_object(tmp_path):
    image = picture(tmp_path, pointed=(3, 4))
    hand = hand_position(image.size)
    for object_id in (3, 4):
        x1, y1, x2, y2 = KITCHEN.object(object_id).bbox
        target = ((x1 + x2) / 2, (y1 + y2) / 2)
        for t in (0.3, 0.6):
            x = round(hand[0] + t * (target[0] - hand[0]))
            y = round(hand[1] + t * (target[1] - hand[1]))
            assert image.getpixel((x, y)) == POINTED, (object_id, t)
    assert image.getpixel((int(hand[0]), int(hand[1]))) == POINTED  # the hand


def test_no_gesture_draws_no_pointing_colour_at_all(tmp_path):
    image = picture(tmp_path, pointing=False, pointed=())
    assert count(image, POINTED) == 0
    assert count(image.crop((0, 0, 200, 24)), NO_POINTING) > 0  # the caption says so
    assert count(picture(tmp_path, pointing=True, pointed=()), POINTED) > 0  # at nothing


def test_a_scene_without_a_photo_gets_a_drawn_table_big_enough_for_its_boxes(tmp_path):
    image = picture(tmp_path, image=None)
    assert image.size == (640, 480)
    assert image.getpixel((5, 200)) == (176, 132, 88)  # the table colour of scenes/draw.py


# ----------------------------------------------------------------- terminal protocols

@pytest.mark.parametrize("env, tty, expected", [
    ({"TERM": "xterm-kitty"}, True, "kitty"),
    ({"TERM": "xterm-256color", "KITTY_WINDOW_ID": "1"}, True, "kitty"),
    ({"TERM_PROGRAM": "ghostty"}, True, "kitty"),
    ({"TERM_PROGRAM": "iTerm.app"}, True, "iterm"),
    ({"TERM_PROGRAM": "WezTerm"}, True, "iterm"),
    ({"LC_TERMINAL": "iTerm2"}, True, "iterm"),
    ({"TERM": "foot"}, True, "sixel"),
    ({"TERM": "mlterm"}, True, "sixel"),
    ({"TERM": "xterm-256color"}, True, "none"),
    ({"TERM": "xterm-kitty"}, False, "none"),  # piped: never escape codes
    ({"TERM": "tmux-256color", "TMUX": "/tmp/tmux-0/default,1,0"}, True, "none"),
    ({"TERM": "xterm-kitty", "TMUX": "/tmp/tmux-0/default,1,0"}, True, "none"),
])
def test_protocol_detection_from_the_environment(env, tty, expected):
    assert terminal_image.detect(env, tty) == expected
    assert terminal_image.choose("auto", env, tty) == expected


def test_an_explicit_protocol_wins_and_a_bad_one_is_one_line():
    assert terminal_image.choose("sixel", {"TERM": "xterm-kitty"}, False) == "sixel"
    with pytest.raises(ValueError, match="expected one of auto, kitty, iterm, sixel, none"):
        terminal_image.choose("png", {}, True)


def _png() -> bytes:
    image = Image.effect_noise((200, 150), 80).convert("RGB")  # noise: a PNG over 4096 bytes
    return terminal_image.png_bytes(image)


def test_kitty_escape_codes_carry_the_png_in_chunks():
    png = _png()
    codes = terminal_image.kitty(png, columns=64)
    parts = re.findall(r"\x1b_G([^;]*);([^\x1b]*)\x1b\\", codes)
    assert len(parts) > 1 and codes.endswith("\x1b\\\n")
    assert parts[0][0] == "f=100,a=T,q=2,c=64,m=1"
    assert [keys for keys, _ in parts[1:]] == ["m=1"] * (len(parts) - 2) + ["m=0"]
    assert all(len(chunk) <= 4096 for _, chunk in parts)
    assert base64.b64decode("".join(chunk for _, chunk in parts)) == png


def test_iterm_escape_code_is_one_osc_1337_with_the_png():
    png = _png()
    codes = terminal_image.iterm(png, name="two_cups.png", columns=64)
    match = re.fullmatch(r"\x1b\]1337;File=([^:]*):([A-Za-z0-9+/=]+)\x07\n", codes)
    assert match
    fields = dict(item.split("=", 1) for item in match.group(1).split(";"))
    assert fields["inline"] == "1" and fields["size"] == str(len(png)) and fields["width"] == "64"
    assert base64.b64decode(fields["name"]) == b"two_cups.png"
    assert base64.b64decode(match.group(2)) == png


def _decode_sixel(codes: str) -> tuple[list[list[int]], dict[int, tuple[int, int, int]]]:
    """A small sixel reader: colour index per pixel, and the palette (percent RGB)."""
    body = codes[codes.index("\x1bPq") + 3: codes.rindex("\x1b\\")]
    header = re.match(r'"1;1;(\d+);(\d+)', body)
    width, height = int(header.group(1)), int(header.group(2))
    body = body[header.end():]
    grid = [[-1] * width for _ in range(height)]
    palette, colour, x, top, i = {}, 0, 0, 0, 0
    while i < len(body):
        c = body[i]
        if c == "#":
            m = re.match(r"#(\d+)(;2;(\d+);(\d+);(\d+))?", body[i:])
            colour = int(m.group(1))
            if m.group(2):
                palette[colour] = (int(m.group(3)), int(m.group(4)), int(m.group(5)))
            i += m.end()
            continue
        repeat = 1
        if c == "!":
            m = re.match(r"!(\d+)", body[i:])
            repeat, i = int(m.group(1)), i + m.end()
            c = body[i]
        if c == "$":
            x = 0
        elif c == "-":
            x, top = 0, top + 6
        else:
            bits = ord(c) - 63
            for _ in range(repeat):
                for bit in range(6):
                    if bits >> bit & 1 and top + bit < height:
                        grid[top + bit][x] = colour
                x += 1
        i += 1
    return grid, palette


def test_sixel_encodes_every_pixel_in_its_quantised_colour():
    image = Image.open(KITCHEN.image).convert("RGB").resize((120, 90))
    grid, palette = _decode_sixel(terminal_image.sixel(image))
    expected = image.quantize(colors=terminal_image.SIXEL_COLOURS, dither=Image.Dither.NONE)
    assert len(grid) == 90 and len(grid[0]) == 120
    assert [index for row in grid for index in row] == list(expected.tobytes())
    r, g, b = palette[grid[45][60]]
    original = image.getpixel((60, 45))
    assert all(abs(p * 255 / 100 - o) < 40 for p, o in zip((r, g, b), original))


def test_no_protocol_gives_no_escape_codes():
    assert terminal_image.inline(Image.new("RGB", (4, 4)), "none") == ""


# ----------------------------------------------------------------- the chat's /show

def session_with_view(tmp_path, protocol, opened=False):
    session, console, clock = make_session("two_cups")
    written = io.StringIO()
    view = attach(session, SceneView(console, lambda: file_scene_snapshot(session), protocol,
                                     tmp_path / "pictures", opener=lambda path: None if opened else "no desktop",
                                     write=written.write))
    return session, console, view, written


def test_show_without_image_support_or_viewer_says_why_and_where_the_png_is(tmp_path):
    session, console, view, written = session_with_view(tmp_path, "none")
    session.handle("/show")
    text = console.export_text()
    assert f"Cannot open the scene picture here: no desktop. The picture is {view.path}" in text
    assert view.path == tmp_path / "pictures" / "two_cups.png" and view.path.is_file()
    assert written.getvalue() == ""


def test_show_opens_the_viewer_when_there_is_a_desktop(tmp_path):
    session, console, view, _ = session_with_view(tmp_path, "none", opened=True)
    session.handle("/show")
    assert f"Opened the scene picture in the image viewer: {view.path}" in console.export_text()


@pytest.mark.parametrize("protocol, start", [("kitty", "\x1b_G"), ("iterm", "\x1b]1337;File="),
                                             ("sixel", "\x1bPq")])
def test_show_draws_inline_on_a_terminal_that_can(tmp_path, protocol, start):
    session, console, view, written = session_with_view(tmp_path, protocol)
    session.handle("/show")
    assert written.getvalue().startswith(start)
    assert f"(scene picture: {view.path})" in console.export_text()


def test_the_png_follows_the_pointing(tmp_path):
    session, console, view, _ = session_with_view(tmp_path, "none")
    assert view.refresh() is True  # first picture: drawn and its path printed
    assert view.refresh() is False  # nothing changed
    x1, y1, x2, y2 = (int(v) for v in session.scene.object(2).bbox)
    with Image.open(view.path) as png:
        assert png.convert("RGB").getpixel((x1, (y1 + y2) // 2)) == POINTED  # scene: 1 and 2
    session.handle("/point 1")
    assert view.refresh() is True
    with Image.open(view.path) as png:
        assert png.convert("RGB").getpixel((x1, (y1 + y2) // 2)) == BOX
    assert console.export_text().count("Scene picture with the ids") == 1  # no path spam


def test_a_new_scene_gets_its_own_picture_shown_again(tmp_path):
    session, console, view, written = session_with_view(tmp_path, "kitty")
    view.refresh()
    first = written.getvalue()
    assert first.startswith("\x1b_G")
    session.handle("/point 2")
    view.refresh()
    assert written.getvalue() == first  # a new gesture redraws the PNG, no new inline image
    session.handle("/scene three_bowls")
    assert view.refresh() is True
    assert written.getvalue().count("\x1b_Gf=100") == 2
    assert (tmp_path / "pictures" / "three_bowls.png").is_file()


# ----------------------------------------------------------------- a picture that cannot be drawn

def test_a_picture_that_cannot_be_drawn_is_one_line_and_the_chat_goes_on(tmp_path):
    from dialog_agent.chat.app import chat_loop

    folder = tmp_path / "scene"
    folder.mkdir()
    Image.new("RGB", (200, 100)).save(folder / "table.png")
    scene = folder / "scene.json"
    scene.write_text('{"image": "table.png", "objects": [{"id": 1, "label": "cup", '
                     '"bbox": [1, 1, 50, 50]}, {"id": 2, "label": "cup", "bbox": [60, 1, 99, 50]}]}')
    session, console, _ = make_session()
    session.handle(f"/scene {scene}")
    (folder / "table.png").write_bytes(b"damaged after loading")  # the first refresh fails
    view = attach(session, SceneView(console, lambda: file_scene_snapshot(session), "kitty",
                                     tmp_path / "pictures", write=io.StringIO().write))
    lines = iter(["/point 2", "/show"])

    def read(prompt: str) -> str:
        line = next(lines, None)
        if line is None:
            raise EOFError
        return line

    assert chat_loop(session, read=read) == 0
    text = console.export_text()
    failed = [line for line in text.splitlines() if "Cannot draw the scene picture" in line]
    assert failed and failed[0].startswith("Cannot draw the scene picture (UnidentifiedImageError")
    assert "the chat goes on without it" in failed[0]
    assert session.pointed == (2,) and view.failed  # the chat went on, without the picture
    assert "Something went wrong" not in text and "Traceback" not in text


def test_a_drawn_table_is_bounded_however_far_a_box_reaches(tmp_path):
    from dialog_agent.cache import SeenObject
    from dialog_agent.perception.scene_image import MAX_SIDE

    far = SeenObject(id=1, label="cup", bbox=(0.0, 0.0, 1e308, 60_000.0))
    image = write_picture(snapshot_of("far", None, [far], True, (1,)), tmp_path / "far.png")
    with Image.open(image) as png:
        assert png.size == (MAX_SIDE, MAX_SIDE)


@pytest.mark.parametrize("env, command, why", [
    ({"DIALOG_AGENT_VIEWER": f"{sys.executable} -c pass"}, [sys.executable, "-c", "pass"], None),
    ({"DIALOG_AGENT_VIEWER": "no-such-viewer-x", "DISPLAY": ":0"}, None,
     "DIALOG_AGENT_VIEWER names no-such-viewer-x, which is not installed"),
    ({"DIALOG_AGENT_VIEWER": "'unclosed"}, None, "DIALOG_AGENT_VIEWER is not a command line"),
    ({}, None, "no desktop (DISPLAY and WAYLAND_DISPLAY are unset)"),
])
def test_the_viewer_is_the_env_command_or_the_desktop_or_a_reason(env, command, why):
    from dialog_agent.chat.scene_view import viewer_command

    found, reason = viewer_command(env, platform="linux")
    assert found == command
    assert (reason is None) if why is None else why in reason


def test_show_runs_the_viewer_of_the_env_variable(tmp_path, monkeypatch):
    """$DIALOG_AGENT_VIEWER is run with the PNG path (here a script that records it)."""
    import time

    from dialog_agent.chat.scene_view import SceneView, attach, file_scene_snapshot

    record = tmp_path / "opened.txt"
    script = tmp_path / "viewer.py"
    script.write_text("import sys, pathlib\n"
                      f"pathlib.Path({str(record)!r}).write_text(sys.argv[1])\n")
    monkeypatch.setenv("DIALOG_AGENT_VIEWER", f"{sys.executable} {script}")
    session, console, clock = make_session("two_cups")
    view = attach(session, SceneView(console, lambda: file_scene_snapshot(session), "none",
                                     tmp_path / "pictures"))
    session.handle("/show")
    assert f"Opened the scene picture in the image viewer: {view.path}" in console.export_text()
    for _ in range(200):  # the viewer runs on its own; wait for it to have started
        if record.exists() and record.read_text():
            break
        time.sleep(0.05)
    assert record.read_text() == str(view.path)
