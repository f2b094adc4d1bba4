"""What the chat shows while the NLU model loads in the background (issue 13 item 9).

The model (its weights; torch too for the scratch model) takes seconds to load on a busy CPU. The chat starts it in a
thread (`LazyNLU`) and lets the user read the scene and type meanwhile; this module makes
that visible: a line at the start, a prompt that says the model is still loading, a note
once it is ready, and, when the first request has to wait, a message that counts the
seconds (a spinner on a terminal) instead of a silent pause.

Everything here takes the NLU as "anything with `ready`, `seconds`, `description` and
`wait()`"; an NLU without `ready` (a test fake, an already loaded model) is always ready.
"""
from __future__ import annotations

import time
from typing import Any

from rich.console import Console

import prompts

POLL_S = 0.1


def _say(key: str, **fields: Any) -> str:
    return prompts.sentence("chat_ui", key, **{k: str(v) for k, v in fields.items()})


def is_ready(nlu: Any) -> bool:
    return bool(getattr(nlu, "ready", True))


class LoadingView:
    """Tells the user about one background load, each message once."""

    def __init__(self, console: Console, nlu: Any) -> None:
        self.console, self.nlu = console, nlu
        self._told_ready = is_ready(nlu)

    def announce(self) -> None:
        """At the start: the model is loading and the user may type already."""
        if not self._told_ready:
            self.console.print(_say("loading_background", where=self.nlu.description),
                               style="dim", highlight=False)

    def prompt(self, prompt: str) -> str:
        """The input prompt, marked while the model is still loading."""
        return prompt if is_ready(self.nlu) else _say("prompt_loading", prompt=prompt)

    def note_if_ready(self) -> None:
        """Once the load has finished (while the user typed): say so, once."""
        if self._told_ready or not is_ready(self.nlu):
            return
        self._told_ready = True
        if getattr(self.nlu, "error", None) is None:  # a failure is shown on the turn
            self.console.print(_say("ready_background", seconds=f"{self.nlu.seconds:.1f}"),
                               style="dim", highlight=False)

    def wait(self) -> None:
        """Block until the model is there, showing the wait (the first request needs it).
        A failed load is not raised here: the session reports it on the turn."""
        if is_ready(self.nlu):
            self.note_if_ready()
            return
        started = time.monotonic()
        where = self.nlu.description
        if self.console.is_terminal:
            with self.console.status(_say("waiting", where=where, seconds=0)) as spinner:
                while not is_ready(self.nlu):
                    time.sleep(POLL_S)
                    spinner.update(_say("waiting", where=where,
                                        seconds=f"{time.monotonic() - started:.0f}"))
        else:
            self.console.print(_say("waiting_plain", where=where), style="dim", highlight=False)
            while not is_ready(self.nlu):
                time.sleep(POLL_S)
        self._told_ready = True
        if getattr(self.nlu, "error", None) is None:
            self.console.print(_say("ready_after_wait", seconds=f"{self.nlu.seconds:.1f}",
                                    waited=f"{time.monotonic() - started:.1f}"),
                               style="dim", highlight=False)
