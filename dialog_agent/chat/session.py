"""One chat session: a scene, a dialog manager and the user's lines, one at a time.

The session knows nothing about terminals: `handle(line)` takes what the user typed and
prints through a rich Console, so tests drive it with a recording console and a fake NLU.
Pointing is simulated: `/point 2 5` tells the scene provider that the user now points at
objects 2 and 5, at the current time, and the manager decides whether that answers a
question (within the pointing window) or just updates what it sees.

The NLU may still be loading when the session starts (torch is slow to import): it is given
as a `LazyNLU`, and the first utterance waits for it.
"""
from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any, Callable

from rich.console import Console

import prompts
from dialog_agent.chat import render
from dialog_agent.chat.commands import Command, CommandError, is_command, parse_command
from dialog_agent.state import DialogSettings

_DEFAULTS = DialogSettings()


def say(key: str, **fields: Any) -> str:
    return prompts.sentence("chat", key, **{k: str(v) for k, v in fields.items()})


class LazyNLU:
    """An NLU built in a background thread; `predict` waits until it is there.

    Why: loading the model imports torch (seconds), and the user should see the scene and
    type the first request meanwhile."""

    def __init__(self, build: Callable[[], Any], description: str) -> None:
        self.description = description
        self._build = build
        self._nlu: Any = None
        self._error: BaseException | None = None
        self._seconds = 0.0
        self._done = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self) -> "LazyNLU":
        if self._thread is None:
            self._thread = threading.Thread(target=self._load, name="nlu-loader", daemon=True)
            self._thread.start()
        return self

    def _load(self) -> None:
        started = time.perf_counter()
        try:
            self._nlu = self._build()
        except BaseException as error:  # reported to the user on first use
            self._error = error
        self._seconds = time.perf_counter() - started
        self._done.set()

    @property
    def ready(self) -> bool:
        return self._done.is_set()

    @property
    def seconds(self) -> float:
        return self._seconds

    def wait(self) -> Any:
        """The loaded NLU; raises RuntimeError (one line) when loading failed."""
        self.start()
        self._done.wait()
        if self._error is not None:
            raise RuntimeError(say("model_failed", reason=_one_line(self._error)))
        return self._nlu

    def predict_detailed(self, sources, *, num_beams: int = 4):
        return self.wait().predict_detailed(sources, num_beams=num_beams)


def _one_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__


class ChatSession:
    """The state of one `dialog-agent chat`: scene, provider, manager and conversation id."""

    def __init__(
        self,
        console: Console,
        scene_path: str | Path,
        nlu: Any,
        clarifier: Any,
        *,
        clock: Callable[[], float] = time.monotonic,
        max_rounds: int = _DEFAULTS.max_rounds,
        pointing_window_s: float = _DEFAULTS.pointing_window_s,
        confirm: bool = _DEFAULTS.confirm,
        store: Any = None,
        conversation_id: str | None = None,
    ) -> None:
        self.console = console
        self.nlu = nlu
        self.clarifier = clarifier
        self.clock = clock
        self.options = dict(max_rounds=max_rounds, pointing_window_s=pointing_window_s,
                            confirm=confirm, store=store)
        self.conversation_id = conversation_id
        self.load_scene(scene_path)

    # ----------------------------------------------------------------- scene

    def load_scene(self, scene_path: str | Path) -> None:
        """Switch to a scene: a new provider and manager, a new conversation.
        Raises SceneFileError (one line) for a bad file; the old scene stays then."""
        from dialog_agent.manager import DialogManager
        from dialog_agent.perception.scene_file import SceneFileProvider, load_scene

        scene = load_scene(scene_path)
        provider = SceneFileProvider(scene)
        manager = DialogManager(self.nlu, self.clarifier, provider, clock=self.clock,
                                **self.options)
        self.scene, self.provider, self.manager = scene, provider, manager
        self.pointing, self.pointed = scene.pointing, tuple(scene.pointed)
        self.cid = manager.start(self.conversation_id)
        self.conversation_id = None  # only the first scene resumes a stored conversation

    def show_scene(self) -> None:
        self.console.print(render.scene_table(
            self.scene.name, self.scene.objects, self.pointing, self.pointed,
            self.scene.image.name if self.scene.image else None))

    # ----------------------------------------------------------------- input

    def handle(self, line: str) -> bool:
        """Act on one line the user typed; False when the chat should end."""
        if is_command(line):
            return self._command(line)
        if not line.strip():
            self.console.print(say("empty_utterance"), style="dim")
            return True
        try:
            if not getattr(self.nlu, "ready", True):  # the first request waits for the model
                self.console.print(say("loading_model", where=self.nlu.description), style="dim")
                self.nlu.wait()
                self.console.print(say("model_ready", seconds=f"{self.nlu.seconds:.1f}"),
                                   style="dim")
            turn = self.manager.say(self.cid, line)
        except RuntimeError as error:  # the NLU could not be loaded
            self.console.print(str(error), style="bold red")
            return True
        self._show_turn(turn)
        return True

    def _command(self, line: str) -> bool:
        from dialog_agent.scenes import list_demo_scenes

        try:
            command = parse_command(line, self.scene.ids, list_demo_scenes())
        except CommandError as error:
            self.console.print(str(error), style="bold red")
            return True
        handler = getattr(self, "_cmd_" + command.name.lstrip("/"))
        return handler(command)

    def _cmd_quit(self, command: Command) -> bool:
        return False

    def _cmd_help(self, command: Command) -> bool:
        from dialog_agent.scenes import list_demo_scenes

        self.console.print(say("help", demo_scenes=", ".join(list_demo_scenes())), highlight=False)
        return True

    def _cmd_state(self, command: Command) -> bool:
        self.console.print(render.state_view(self.cid, self.manager.state(self.cid)))
        return True

    def _cmd_reset(self, command: Command) -> bool:
        self.manager.reset(self.cid)
        self.console.print(say("reset_done"), style="dim")
        return True

    def _cmd_scene(self, command: Command) -> bool:
        from dialog_agent.perception.scene_file import SceneFileError
        from dialog_agent.scenes import demo_scene_path, list_demo_scenes

        target = Path(command.argument).expanduser()
        if not target.is_file() and command.argument in list_demo_scenes():
            target = demo_scene_path(command.argument)
        elif not target.is_file():
            self.console.print(say("scene_error", reason=f"{command.argument}: no such file or "
                                   f"demo scene (demo scenes: {', '.join(list_demo_scenes())})"),
                               style="bold red")
            return True
        try:
            self.load_scene(target)
        except (SceneFileError, OSError) as error:
            self.console.print(say("scene_error", reason=_one_line(error)), style="bold red")
            return True
        self.console.print(say("scene_loaded", scene=self.scene.name, count=len(self.scene.objects)),
                           style="dim")
        self.show_scene()
        return True

    def _cmd_point(self, command: Command) -> bool:
        self.provider.point(command.ids, at=self.clock(), pointing=command.pointing)
        self.pointing, self.pointed = command.pointing, command.ids
        self.console.print(render.pointing_text(self.scene.objects, self.pointing, self.pointed))
        try:
            turn = self.manager.poll(self.cid)
        except RuntimeError as error:
            self.console.print(str(error), style="bold red")
            return True
        if turn is not None:
            self._show_turn(turn)
        elif (note := self.manager.gesture_note(self.cid)) is not None:
            self.console.print(note, style="dim", highlight=False)
        return True

    # ----------------------------------------------------------------- output

    def _show_turn(self, turn: Any) -> None:
        self.console.print(render.turn_view(turn))
        state = self.manager.state(self.cid)
        value = state.state.value
        rounds = f", round {state.rounds}/{self.options['max_rounds']}" if state.rounds else ""
        self.console.print(f"[{value}{rounds}]", style="dim", highlight=False, markup=False)
