"""The chat's scene picture: drawn on start, kept up to date, shown inline or as a PNG path.

The picture (dialog_agent/chat/picture.py) is rewritten to one PNG file whenever what it
shows changes (a /point, a /scene, a new video frame), so an image viewer left open on it
follows the conversation. On a terminal that shows images (terminal_image.py) the picture
is drawn inline at the start, after /scene and on /show; otherwise the chat prints the
PNG's path, and /show opens it in $DIALOG_AGENT_VIEWER or the desktop's viewer, or says
why it cannot (no desktop, no xdg-open, a viewer that is not installed). A picture
that cannot be drawn (an unreadable image, a full disk) is said in one line, and the chat
goes on without it: the picture is a help, never a reason to stop the conversation.
"""
from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable

from rich.console import Console

import prompts
from dialog_agent.chat import terminal_image
from dialog_agent.chat.safe_text import clean
from dialog_agent.chat.picture import Snapshot, scene_picture, snapshot_of

INLINE_COLUMNS = 64  # how wide an inline picture is drawn, in terminal cells


def _say(key: str, **fields: Any) -> str:
    return prompts.sentence("chat_ui", key, **{k: str(v) for k, v in fields.items()})


def file_scene_snapshot(session: Any) -> Snapshot:
    """What a chat on a scene file shows: the scene and the simulated gesture."""
    scene = session.scene
    return snapshot_of(scene.name, scene.image, scene.objects, session.pointing, session.pointed)


VIEWER_ENV = "DIALOG_AGENT_VIEWER"  # an image viewer command that /show runs with the PNG path


def viewer_command(env: dict[str, str] | None = None,
                   platform: str = sys.platform) -> tuple[list[str] | None, str | None]:
    """(how to open a file in an image viewer, None), or (None, why there is none here):
    $DIALOG_AGENT_VIEWER when set, else the desktop's opener (open, xdg-open)."""
    env = dict(os.environ) if env is None else env
    custom = env.get(VIEWER_ENV, "").strip()
    if custom:
        try:
            command = shlex.split(custom)
        except ValueError as error:
            return None, _say("viewer_bad_env", env=VIEWER_ENV, error=error)
        if not command or shutil.which(command[0]) is None:
            return None, _say("viewer_missing", env=VIEWER_ENV, program=command[0] if command else custom)
        return command, None
    if platform == "darwin":
        return ["open"], None
    if platform.startswith("win"):
        return None, None  # os.startfile, not a command
    if not (env.get("DISPLAY") or env.get("WAYLAND_DISPLAY")):
        return None, _say("viewer_no_desktop", env=VIEWER_ENV)
    if shutil.which("xdg-open") is None:
        return None, _say("viewer_no_xdg_open", env=VIEWER_ENV)
    return ["xdg-open"], None


class SceneView:
    """Keeps the PNG in step with a session and shows it the way the terminal can."""

    def __init__(self, console: Console, snapshot: Callable[[], Snapshot], protocol: str,
                 directory: str | Path | None = None,
                 opener: Callable[[Path], str | None] | None = None,
                 write: Callable[[str], None] | None = None) -> None:
        self.console = console
        self.snapshot = snapshot
        self.protocol = protocol
        self.directory = Path(directory) if directory else Path(
            tempfile.mkdtemp(prefix="dialog-agent-chat-"))
        self.directory.mkdir(parents=True, exist_ok=True)  # OSError: the caller says where
        self.opener = opener or _open_in_viewer  # None when opened, else why it could not be
        self._write = write or _raw_writer(console)
        self._last: Snapshot | None = None
        self.path: Path | None = None
        self.failed = False  # drawing failed once: the chat goes on without the picture

    def refresh(self) -> bool:
        """Redraw the PNG if what it shows changed; True when it did. A new scene (another
        name) is also shown again, inline or as its path."""
        if self.failed:
            return False
        try:
            snapshot = self.snapshot()
            if snapshot == self._last:
                return False
            new_scene = self._last is None or snapshot.name != self._last.name
            self._draw(snapshot)
            if new_scene:
                self._present(snapshot, explicit=False)
            return True
        except Exception as error:  # noqa: BLE001 (any failure to draw: told, then no picture)
            self._give_up(error)
            return False

    def show(self) -> None:
        """/show: draw the current picture and show it (inline, or open it / print its path)."""
        if self.failed:
            self._tell_failed(self._failure)
            return
        try:
            snapshot = self.snapshot()
            self._draw(snapshot)
            self._present(snapshot, explicit=True)
        except Exception as error:  # noqa: BLE001
            self._give_up(error)

    def _give_up(self, error: Exception) -> None:
        self.failed = True
        self._failure = f"{type(error).__name__}: {clean(error, limit=120)}"
        self._tell_failed(self._failure)

    def _tell_failed(self, described: str) -> None:
        self.console.print(_say("picture_failed", error=described), style="yellow",
                           highlight=False, markup=False, soft_wrap=True)

    def _draw(self, snapshot: Snapshot) -> None:
        self._last = snapshot
        self.path = self.directory / f"{_safe(snapshot.name)}.png"
        self.directory.mkdir(parents=True, exist_ok=True)
        self._image = scene_picture(snapshot)
        self._image.save(self.path, format="PNG")

    def _present(self, snapshot: Snapshot, explicit: bool) -> None:
        if self.protocol != "none":
            self._write(terminal_image.inline(self._image, self.protocol, INLINE_COLUMNS))
            self.console.print(_say("picture_inline", path=self.path), style="dim",
                               highlight=False, markup=False, soft_wrap=True)
            return
        if explicit:
            why_not = self.opener(self.path)
            key = "picture_opened" if why_not is None else "picture_not_opened"
            self.console.print(_say(key, path=self.path, reason=why_not), style="dim",
                               highlight=False, markup=False, soft_wrap=True)
            return
        self.console.print(_say("picture_path", path=self.path), style="dim",
                           highlight=False, markup=False, soft_wrap=True)


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name) or "scene"


def _raw_writer(console: Console) -> Callable[[str], None]:
    """Escape codes go straight to the console's file (rich would count them as text)."""
    def write(codes: str) -> None:
        console.file.write(codes)
        console.file.flush()
    return write


def _open_in_viewer(path: Path) -> str | None:
    """Open the picture in the viewer; None when it was started, else why not."""
    command, why_not = viewer_command()
    try:
        if command is None and why_not is None:  # Windows
            os.startfile(str(path))  # type: ignore[attr-defined]
            return None
        if command is None:
            return why_not
        subprocess.Popen([*command, str(path)], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
        return None
    except OSError as error:
        return _say("viewer_failed", command=" ".join(command or ["startfile"]),
                    error=error.strerror or error)


def attach(session: Any, view: SceneView) -> SceneView:
    """Give the session its view (what /show uses)."""
    session.scene_view = view
    return view


def view_of(session: Any) -> SceneView:
    """The session's view; a session built without one (tests, scripts) gets a PNG-only view."""
    view = getattr(session, "scene_view", None)
    if view is None:
        view = attach(session, SceneView(session.console, lambda: file_scene_snapshot(session),
                                         "none"))
    return view
