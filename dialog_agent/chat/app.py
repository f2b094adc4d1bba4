"""The chat's outer loop: build the session from command-line options, read lines, stop
cleanly on /quit, end of input (Ctrl-D) or Ctrl-C."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Callable

from rich.console import Console

from cli.errors import CliError
from dialog_agent.chat.commands import is_command
from dialog_agent.chat.loading import LoadingView
from dialog_agent.chat.session import ChatSession, LazyNLU, say


def _load_nlu(model_dir: str | None, threads: int = 1):
    """Runs in the loader thread. One torch thread by default: decoding one short sentence
    is ~100x faster on one thread than on two busy ones (measured on the shared 2 cores)."""
    import torch

    from dialog_agent.nlu.t5 import load_nlu

    torch.set_num_threads(max(1, threads))
    return load_nlu(model_dir) if model_dir else load_nlu()


def build_clarifier(console: Console, args: argparse.Namespace):
    """The clarifier the options ask for; a CLIP fallback is shown as a warning."""
    from dialog_agent.clarifiers import make_clarifier

    if args.clarifier != "clip":
        return make_clarifier("attribute")
    console.print(say("loading_clip"), style="dim")
    pretrained = args.clip_pretrained
    checkpoint = None
    if pretrained and Path(pretrained).expanduser().is_file():
        pretrained, checkpoint = None, str(Path(pretrained).expanduser())
    try:
        clarifier = make_clarifier("clip", clip_model=args.clip_model,
                                   clip_pretrained=pretrained, clip_checkpoint=checkpoint)
    except (OSError, ValueError) as error:
        raise CliError(f"--clarifier clip: {error}") from None
    reason = getattr(clarifier, "fallback_reason", None)
    if reason:
        console.print(say("warning", message=reason), style="yellow")
    return clarifier


def build_session(console: Console, args: argparse.Namespace, scene_path: Path,
                  model_description: str) -> ChatSession:
    nlu = LazyNLU(lambda: _load_nlu(args.model, args.threads), model_description).start()
    clarifier = build_clarifier(console, args)
    store = None
    if args.store:
        from dialog_agent.store import ConversationStore, StoreError

        try:
            store = ConversationStore(args.store)
        except StoreError as error:
            raise CliError(str(error)) from None
    session = ChatSession(
        console, scene_path, nlu, clarifier, max_rounds=args.max_rounds,
        pointing_window_s=args.pointing_window, confirm=args.confirm, store=store,
        conversation_id=args.conversation,
    )
    console.print(say("welcome"), style="bold", highlight=False)
    state = session.manager.state(session.cid)
    if state.turns:  # a conversation resumed from the store
        console.print(say("resumed", cid=session.cid, state=state.state.value,
                          last=state.last_response or "-"), style="dim", highlight=False)
    return session


def chat_loop(session: ChatSession, read: Callable[[str], str] | None = None) -> int:
    """Read and handle lines until /quit or end of input. When input is not a terminal
    (a script pipes lines in), each line is echoed so the transcript reads like a chat."""
    interactive = sys.stdin.isatty() and read is None
    if interactive:
        try:
            import readline  # noqa: F401 - line editing and history for input()
        except ImportError:
            pass
    read = read or input
    prompt = say("prompt")
    loading = LoadingView(session.console, session.nlu)
    loading.announce()
    picture = getattr(session, "scene_view", None)  # set by `dialog-agent chat`
    if picture is not None:
        picture.refresh()
    live = getattr(session, "live", None)  # chat --video / --camera
    if live is not None:
        live.prompt, live.interactive = (lambda: loading.prompt(prompt)), interactive
        read = live.wrap_read(read)
        live.start()
    while True:
        try:
            line = read(loading.prompt(prompt) if interactive else "")
        except (EOFError, KeyboardInterrupt):
            session.console.print()
            break
        if not interactive:
            session.console.print(f"{prompt}{line}", highlight=False, markup=False)
        if live is not None and live.intercepts(line):
            continue
        try:
            loading.note_if_ready()
            if line.strip() and not is_command(line):
                loading.wait()  # a request needs the model: show the wait
            if not session.handle(line):
                break
            if picture is not None:
                picture.refresh()  # the PNG follows /point, /scene and the video
        except KeyboardInterrupt:
            session.console.print()
            break
        except Exception as error:  # a bug must not end the user's conversation
            session.console.print(say("internal_error", error=f"{type(error).__name__}: {error}"),
                                  style="bold red", markup=False)
    if live is not None:
        live.stop()
    session.console.print(say("bye"), style="dim")
    return 0
