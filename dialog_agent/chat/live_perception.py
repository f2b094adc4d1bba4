"""The chat on a video file or a camera: the video pointing pipeline as the chat's perception
(issue 13 item 7), with a live status line ("pointing at: cup (0.93)").

The video provider (dialog_agent/perception/video/provider.py) turns frames into pointing
updates when it is polled. In the chat nothing else polls while the user types, so a
background thread does: every `interval` it polls the dialog manager (which polls the
provider; the manager's lock keeps it apart from the user's turns), prints a turn when a
gesture answers a question, and prints the status line when it changes. On a terminal the
line is printed above the prompt and the prompt is drawn again with what the user had typed.

In this mode /point and /scene would fight the camera, so they are answered with one line.
"""
from __future__ import annotations

import sys
import threading
import warnings
from typing import Any, Callable, Sequence

from rich.console import Console

import prompts
from dialog_agent.chat import render
from dialog_agent.chat.picture import Snapshot, snapshot_of
from dialog_agent.perception.base import PointingUpdate

BLOCKED_COMMANDS = ("/point", "/scene")
INTERVAL_S = 0.03
SHOWN_CANDIDATES = 3


def _say(key: str, **fields: Any) -> str:
    return prompts.sentence("chat_ui", key, **{k: str(v) for k, v in fields.items()})


def open_video(source: int | str, *, detections: str | None = None, weights: str | None = None,
               keypoints: Any = None, **options: Any) -> Any:
    """A VideoProvider for a camera index or a video file, ready to run (the keypoint
    estimator is built now, so a missing extra fails here). Raises VideoSourceError or
    DetectionsError with one line; OpenCV's own warnings are silenced."""
    from dialog_agent.perception.video.detectors import FileDetections, UltralyticsDetector
    from dialog_agent.perception.video.provider import VideoProvider, VideoSourceError, _cv2

    cv2 = _cv2()
    # torch, imported by the NLU thread after mediapipe, warns about a re-registered kernel
    # in the middle of the user's prompt; it changes nothing for the CPU decoder.
    warnings.filterwarnings("ignore", message="Warning only once for all operators")
    try:
        cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
    except AttributeError:  # an OpenCV build without the logging module
        pass
    detector = FileDetections(detections) if detections else (
        UltralyticsDetector(weights) if weights else None)
    provider = VideoProvider(source, detector=detector, keypoints=keypoints, **options)
    try:
        provider.keypoint_source()
    except VideoSourceError:
        provider.close()
        raise
    return provider


def status_text(provider: Any, update: PointingUpdate | None) -> str:
    """One line: what perception sees now, or the last gesture it recognised."""
    if provider.state == "pointing":
        text = _say("live_holding")
    elif update is not None and update.pointing and update.candidates:
        ranked = sorted(update.candidates, key=lambda c: -c.score)[:SHOWN_CANDIDATES]
        text = _say("live_pointing", candidates=", ".join(
            f"{c.label} ({c.score:.2f})" for c in ranked))
    elif update is not None and update.pointing:
        text = _say("live_pointing_nothing")
    elif provider.state == "no person":
        text = _say("live_no_person")
    else:
        text = _say("live_no_pointing")
    if provider.ended:
        text += " " + (_say("live_ended_error", error=provider.error) if provider.error
                       else _say("live_ended"))
    return text


def video_snapshot(provider: Any, name: str, update: PointingUpdate | None) -> Snapshot:
    """The latest gesture frame with the detected boxes and the gesture's candidates."""
    pointed = tuple(c.id for c in update.candidates) if update is not None else ()
    return snapshot_of(name, provider.image_path(), provider.objects(),
                       update is not None and update.pointing, pointed)


def use_provider(session: Any, provider: Any) -> None:
    """Make `provider` the session's perception: a new dialog manager over it, with the
    session's NLU, clarifier, clock and options, continuing the session's conversation id
    (so a stored conversation keeps the id the chat printed)."""
    from dialog_agent.dialog.manager import DialogManager

    manager = DialogManager(session.nlu, session.clarifier, provider, clock=session.clock,
                            **session.options)
    session.provider, session.manager = provider, manager
    session.pointing, session.pointed = False, ()
    session.cid = manager.start(session.cid)


class LivePerception:
    """Polls the video through the session's manager and keeps the user informed."""

    def __init__(self, session: Any, provider: Any, name: str,
                 prompt: Callable[[], str] | None = None, interactive: bool = False,
                 interval: float = INTERVAL_S) -> None:
        self.session, self.provider, self.name = session, provider, name
        self.console: Console = session.console
        self.prompt = prompt or (lambda: "")
        self.interactive = interactive
        self.interval = interval
        self.status: str | None = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._print_lock = threading.Lock()
        self._at_prompt = False  # the main thread is in input(): redraw the prompt after a line

    def wrap_read(self, read: Callable[[str], str]) -> Callable[[str], str]:
        """`read` (input), noting while it runs that the prompt is on the screen."""
        def reading(prompt: str) -> str:
            self._at_prompt = True
            try:
                return read(prompt)
            finally:
                self._at_prompt = False
        return reading

    # -- what the chat loop calls ------------------------------------------------------
    def intercepts(self, line: str) -> bool:
        """/point and /scene have no meaning on a live video: say so (True: handled)."""
        words = line.strip().split()
        if words and words[0].lower() in BLOCKED_COMMANDS:
            self.console.print(_say("live_no_command", command=words[0].lower()),
                               style="bold red", highlight=False, markup=False)
            return True
        return False

    def snapshot(self) -> Snapshot:
        return video_snapshot(self.provider, self.name, self._update())

    def tick(self) -> None:
        """One poll: a turn when a gesture answers a question, the status when it changed."""
        turn = self.session.manager.poll(self.session.cid)
        if turn is not None:
            self._above_prompt(lambda: self.console.print(render.turn_view(turn)))
        status = status_text(self.provider, self._update())
        if status != self.status:
            self.status = status
            view = getattr(self.session, "scene_view", None)
            if view is not None:
                view.refresh()  # the PNG shows the newest gesture frame
            self._above_prompt(lambda: self.console.print(status, style="bold yellow",
                                                          highlight=False, markup=False))

    def start(self) -> "LivePerception":
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name="live-perception",
                                            daemon=True)
            self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self.provider.close()

    # -- internals ---------------------------------------------------------------------
    def _update(self) -> PointingUpdate | None:
        updates: Sequence[PointingUpdate] = self.provider.updates()
        return updates[-1] if updates else None

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self.tick()
            except Exception as error:  # noqa: BLE001 - the chat must go on without video
                self._above_prompt(lambda: self.console.print(
                    _say("live_failed", error=f"{type(error).__name__}: {error}"),
                    style="bold red", highlight=False, markup=False))
                return
            if self.provider.ended and self.status is not None:
                return
            self._stop.wait(self.interval)

    def _above_prompt(self, show: Callable[[], None]) -> None:
        """Print while the user may be typing: clear the input line, print, and draw the
        prompt and the typed text again (readline keeps the text)."""
        with self._print_lock:
            if not (self.interactive and self._at_prompt and self.console.is_terminal):
                show()
                return
            self.console.file.write("\r\x1b[2K")
            show()
            typed = ""
            try:
                import readline

                typed = readline.get_line_buffer()
            except ImportError:
                pass
            self.console.file.write(self.prompt() + typed)
            self.console.file.flush()


def attach_live(session: Any, live: LivePerception) -> LivePerception:
    session.live = live
    return live


def camera_or_file(camera: int | None, video: str | None) -> tuple[int | str, str]:
    """(source, name for the picture) from --camera N / --video FILE."""
    if camera is not None:
        return camera, f"camera_{camera}"
    assert video is not None
    from pathlib import Path

    return video, f"video_{Path(video).stem}"


def is_interactive() -> bool:
    return sys.stdin.isatty()
