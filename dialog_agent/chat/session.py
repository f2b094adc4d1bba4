"""One chat session: a scene, a dialog manager and the user's lines, one at a time.

The session knows nothing about terminals: `handle(line)` takes what the user typed and
prints through a rich Console, so tests drive it with a recording console and a fake NLU.
Pointing is simulated: `/point 2 5` tells the scene provider that the user now points at
objects 2 and 5, at the current time, and the manager decides whether that answers a
question (within the pointing window) or just updates what it sees.

The NLU may still be loading when the session starts (a second or more; seconds where a
model runs on torch): it is given as a `LazyNLU`, and the first utterance waits for it.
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
from dialog_agent.chat.safe_text import clean, has_undecodable, plain, quote
from dialog_agent.chat.saving import SaveGuard
from dialog_agent.dialog.state import DialogSettings

_DEFAULTS = DialogSettings()


def chat_sentence(key: str, **fields: Any) -> str:
    """The chat sentence `key` of prompts/chat.yaml with its fields filled in."""
    return prompts.sentence("chat", key, **{k: str(v) for k, v in fields.items()})


class LazyNLU:
    """An NLU built in a background thread; `predict` waits until it is there.

    Why: loading the model takes a second or more (its weights; torch too for the scratch
    model), and the user should see the scene and type the first request meanwhile."""

    def __init__(self, build: Callable[[], Any], description: str, domain: Any = None) -> None:
        self.description = description
        self.domain = domain  # the domain the NLU will serve, known before it loads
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

    @property
    def error(self) -> BaseException | None:
        """Why loading failed (None while loading or when it worked)."""
        return self._error

    def wait(self) -> Any:
        """The loaded NLU; raises RuntimeError (one line) when loading failed."""
        self.start()
        self._done.wait()
        if self._error is not None:
            raise RuntimeError(chat_sentence("model_failed", reason=_one_line(self._error)))
        return self._nlu

    def predict_detailed(self, sources, *, num_beams: int = 4):
        return self.wait().predict_detailed(sources, num_beams=num_beams)


def _one_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__


class ChatSession:
    """The state of one `dialog-agent chat`: scene, provider, manager and conversation id."""

    extra_commands: tuple[str, ...] = ()  # slash commands a front end adds (`_cmd_NAME`)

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
        debug: bool = False,
    ) -> None:
        self.console = console
        self.debug = debug  # after each turn, what the NLU and the manager did (chat --debug)
        self.nlu = nlu
        self.clarifier = clarifier
        self.clock = clock
        # The manager saves through the guard: a failed save is reported, not raised.
        self.saver = SaveGuard(store) if store is not None else None
        self.options = dict(max_rounds=max_rounds, pointing_window_s=pointing_window_s,
                            confirm=confirm, store=self.saver)
        self.conversation_id = conversation_id
        self.speak: Callable[[Any], None] | None = None  # chat --say: speaks each turn
        self.load_scene(scene_path)

    # ----------------------------------------------------------------- scene

    def load_scene(self, scene_path: str | Path) -> None:
        """Switch to a scene: a new provider and manager, a new conversation.
        Raises SceneFileError (one line) for a bad file; the old scene stays then."""
        from dialog_agent.dialog.manager import DialogManager
        from dialog_agent.perception.scene_file import SceneFileProvider, load_scene

        scene = load_scene(scene_path, getattr(self.nlu, "domain", None))
        provider = SceneFileProvider(scene)
        manager = DialogManager(self.nlu, self.clarifier, provider, clock=self.clock,
                                **self.options)
        self.scene, self.provider, self.manager = scene, provider, manager
        self.pointing, self.pointed = scene.pointing, tuple(scene.pointed)
        self.cid = manager.start(self.conversation_id)
        self.conversation_id = None  # only the first scene resumes a stored conversation
        self._record_scene(scene_path)

    def _record_scene(self, scene_path: str | Path) -> None:
        """Keep the scene in the conversation (for `conversations export --stories`); a
        stored conversation held in another scene is resumed with a warning, since its
        gestures and object ids belong to that scene."""
        from dialog_agent.dialog.held_in import held_in, scene_reference
        from dialog_agent.domains import domain_reference

        domain = getattr(self.nlu, "domain", None)
        here = scene_reference(scene_path, domain)
        records = held_in(self.manager.state(self.cid))
        if records and records[-1].scene != here:
            self.tell("resumed_other_scene", "yellow", cid=self.cid, then=records[-1].scene,
                      now=here)
        self.manager.record_held_in(self.cid, here, domain_reference(domain))

    def tell(self, key: str, style: str | None = None, **fields: Any) -> None:
        """Print a chat sentence; the fields (user, scene or file text) shown literally."""
        text = chat_sentence(key, **{name: clean(value) for name, value in fields.items()})
        self.console.print(plain(text, style, keep_newlines=True))

    def show_conversation(self) -> None:
        """Which conversation this is (and where it is saved)."""
        if self.saver is not None:
            self.tell("conversation_stored", "dim", cid=self.cid, store=self.saver.path)
        else:
            self.tell("conversation", "dim", cid=self.cid)

    def show_scene(self) -> None:
        self.console.print(render.scene_table(
            self.scene.name, self.scene.objects, self.pointing, self.pointed,
            self.scene.image.name if self.scene.image else None))

    # ----------------------------------------------------------------- input

    def handle(self, line: str) -> bool:
        """Act on one line the user typed; False when the chat should end."""
        if has_undecodable(line):
            self.tell("invalid_utf8", "bold red")
            return True
        try:
            return self._act(line)
        finally:
            self.report_saving()

    def _act(self, line: str) -> bool:
        if is_command(line):
            return self._command(line)
        if not line.strip():
            self.tell("empty_utterance", "dim")
            return True
        try:
            if not getattr(self.nlu, "ready", True):  # the first request waits for the model
                self.tell("loading_model", "dim", where=self.nlu.description)
                self.nlu.wait()
                self.tell("model_ready", "dim", seconds=f"{self.nlu.seconds:.1f}")
            before = self._mark()
            turn = self.manager.say(self.cid, line)
        except RuntimeError as error:  # the NLU could not be loaded
            self.console.print(plain(error, "bold red"))
            return True
        self._show_turn(turn, before)
        return True

    def _command(self, line: str) -> bool:
        from dialog_agent.scenes import list_demo_scenes

        try:
            command = parse_command(line, self.scene.ids, list_demo_scenes(),
                                    self.extra_commands)
        except CommandError as error:
            self.console.print(plain(error, "bold red"))
            return True
        handler = getattr(self, "_cmd_" + command.name.lstrip("/"))
        return handler(command)

    def _cmd_quit(self, command: Command) -> bool:
        return False

    def _cmd_help(self, command: Command) -> bool:
        from dialog_agent.scenes import list_demo_scenes

        self.tell("help", None, demo_scenes=", ".join(list_demo_scenes()))
        return True

    def _cmd_show(self, command: Command) -> bool:
        from dialog_agent.chat.scene_view import view_of

        view_of(self).show()
        return True

    def _cmd_state(self, command: Command) -> bool:
        self.console.print(render.state_view(self.cid, self.manager.state(self.cid)))
        return True

    def _cmd_reset(self, command: Command) -> bool:
        """A new conversation (a new id); the old one is kept as it was, stored or not."""
        self.cid = self.manager.start()
        self.tell("reset_done", "dim", cid=self.cid)
        return True

    def _cmd_scene(self, command: Command) -> bool:
        from dialog_agent.perception.scene_file import SceneFileError
        from dialog_agent.scenes import resolve_scene

        try:
            target = resolve_scene(command.argument, getattr(self.nlu, "domain", None))
        except ValueError as error:
            self.tell("scene_error", "bold red", reason=str(error))
            return True
        try:
            self.load_scene(target)
        except (SceneFileError, OSError, ValueError, RecursionError) as error:
            # ValueError: a reader's decoding or number error that is no SceneFileError yet
            self.tell("scene_error", "bold red", reason=quote(_one_line(error), 200))
            return True
        self.tell("scene_loaded", "dim", scene=self.scene.name, count=len(self.scene.objects))
        self.show_scene()
        self.show_conversation()
        return True

    def _cmd_point(self, command: Command) -> bool:
        self.provider.point(command.ids, at=self.clock(), pointing=command.pointing)
        self.pointing, self.pointed = command.pointing, command.ids
        self.console.print(render.pointing_text(self.scene.objects, self.pointing, self.pointed))
        try:
            before = self._mark()
            turn = self.manager.poll(self.cid)
        except RuntimeError as error:
            self.console.print(plain(error, "bold red"))
            return True
        if turn is not None:
            self._show_turn(turn, before)
        elif (note := self.manager.gesture_note(self.cid)) is not None:
            self.console.print(plain(note, "dim"))
        return True

    # ----------------------------------------------------------------- output

    def _mark(self) -> Any:
        """With --debug, the conversation before a turn (see `debug_view.mark`)."""
        if not self.debug:
            return None
        from dialog_agent.chat.debug_view import mark

        return mark(self.manager.state(self.cid))

    def _show_turn(self, turn: Any, before: Any = None) -> None:
        self.console.print(render.turn_view(turn))
        state = self.manager.state(self.cid)
        value = state.state.value
        rounds = f", round {state.rounds}/{self.options['max_rounds']}" if state.rounds else ""
        self.console.print(plain(f"[{value}{rounds}]", "dim"))
        if before is not None:
            from dialog_agent.chat.debug_view import debug_view

            self.console.print(debug_view(before, state, self.scene.objects,
                                          self.options["max_rounds"]))
        if self.speak is not None:
            self.speak(turn)

    # ----------------------------------------------------------------- saving

    def report_saving(self) -> None:
        """Say on this turn when the store could not be written, or can be again."""
        if self.saver is None:
            return
        news = self.saver.take_news()
        for cid in news.recovered:
            self.tell("saved_again", "green", cid=cid, store=self.saver.path)
        if news.failure is not None:
            from dialog_agent.dialog.store import CONFLICT

            key = "not_saved_conflict" if news.failure.kind == CONFLICT else "not_saved"
            for cid in self.saver.unsaved:
                self.tell(key, "bold red", reason=news.failure, cid=cid,
                          count=self.saver.unsaved_turns(cid))

    def finish(self) -> int:
        """The end of the chat: save what is still unsaved, else write it to a file and say
        where. 0 when everything is in the store, 1 when something was not."""
        if self.saver is None or not self.saver.unsaved:
            return 0
        self.saver.retry()
        for cid in self.saver.take_news().recovered:
            self.tell("saved_again", "green", cid=cid, store=self.saver.path)
        rescued = self.saver.rescue()
        for item in rescued:
            if item.path is not None:
                self.tell("unsaved_rescued", "bold red", count=item.unsaved_turns, cid=item.cid,
                          reason=item.reason, path=item.path)
            else:
                self.tell("unsaved_lost", "bold red", count=item.unsaved_turns, cid=item.cid,
                          reason=item.reason, error=item.error)
        return 1 if rescued else 0
