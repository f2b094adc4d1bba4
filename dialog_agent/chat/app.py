"""The chat's outer loop: build the session from `ChatOptions`, read lines, stop cleanly on
/quit, end of input (Ctrl-D) or Ctrl-C.

A user error that stops the chat before it starts is a `ChatError` (one line). Once the
chat runs, no input ends it: a bug in a turn is told in one line, with the traceback
written to `errors.error_log_path()`.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Callable

from rich.console import Console

from dialog_agent.chat.commands import is_command
from dialog_agent.chat.errors import ChatError, log_internal_error
from dialog_agent.chat.loading import LoadingView
from dialog_agent.chat.options import ChatOptions
from dialog_agent.chat.safe_text import clean, plain
from dialog_agent.chat.session import ChatSession, LazyNLU, chat_sentence

INTERRUPTED = 130  # the exit code of a chat stopped by Ctrl-C during a turn


def _load_nlu(model_dir: str | None, threads: int = 1, domain=None):
    """Runs in the loader thread. One torch thread by default: decoding one short sentence
    is ~100x faster on one thread than on two busy ones (measured on the shared 2 cores)."""
    import torch

    from dialog_agent.nlu.loading import load_nlu

    torch.set_num_threads(max(1, threads))
    return load_nlu(model_dir or None, domain=domain)


def chat_domain(options: ChatOptions):
    """The domain the chat serves (`--domain`, else the model's), before the model loads;
    ChatError when it cannot be read."""
    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.loading import served_domain

    try:
        return served_domain(options.model, options.domain)
    except CheckpointError as error:
        raise ChatError(f"--domain: {error}" if options.domain else str(error)) from None


def build_clarifier(console: Console, options: ChatOptions, domain=None):
    """The clarifier the options ask for (reading the labels of `domain`); a CLIP fallback
    is shown as a warning."""
    from dialog_agent.clarifiers import make_clarifier

    if options.clarifier != "clip":
        return make_clarifier("attribute", domain=domain)
    console.print(plain(chat_sentence("loading_clip"), "dim"))
    pretrained = options.clip_pretrained
    checkpoint = None
    if pretrained and Path(pretrained).expanduser().is_file():
        pretrained, checkpoint = None, str(Path(pretrained).expanduser())
    try:
        clarifier = make_clarifier("clip", clip_model=options.clip_model,
                                   clip_pretrained=pretrained, clip_checkpoint=checkpoint, domain=domain)
    except (OSError, ValueError) as error:
        raise ChatError(f"--clarifier clip: {error}") from None
    reason = getattr(clarifier, "fallback_reason", None)
    if reason:
        console.print(plain(chat_sentence("warning", message=reason), "yellow"))
    return clarifier


def open_store(options: ChatOptions):
    """The conversation store the options name (None without one); ChatError when it
    cannot be used."""
    if not options.store:
        return None
    from dialog_agent.dialog.store import StoreError
    from dialog_agent.dialog.stores import open_store as open_named_store

    try:
        return open_named_store(options.store)
    except StoreError as error:
        raise ChatError(f"--store: {error}") from None


def build_session(console: Console, options: ChatOptions, scene_path: Path,
                  model_description: str, domain=None) -> ChatSession:
    """The session, with the model loading in the background. ChatError when the store
    cannot be used (locked, broken, another schema, an unreadable stored conversation)."""
    from dialog_agent.dialog.store import StoreError

    domain = domain if domain is not None else chat_domain(options)
    chosen = domain if options.domain is not None else None
    nlu = LazyNLU(lambda: _load_nlu(options.model, options.threads, chosen), model_description,
                  domain=domain).start()
    clarifier = build_clarifier(console, options, domain)
    store = open_store(options)
    settings = dict(max_rounds=options.max_rounds, pointing_window_s=options.pointing_window,
                    confirm=options.confirm, store=store, conversation_id=options.conversation,
                    debug=options.debug)
    try:
        if options.corrections_dir is not None:  # dialog-agent interactive
            from dialog_agent.chat.interactive import InteractiveSession

            session: ChatSession = InteractiveSession(
                console, scene_path, nlu, clarifier, corrections_dir=options.corrections_dir,
                **settings)
        else:
            session = ChatSession(console, scene_path, nlu, clarifier, **settings)
    except StoreError as error:
        raise ChatError(f"--store: {error}") from None
    if session.saver is not None:
        failure = session.saver.take_news().failure
        if failure is not None:  # the very first save failed: nothing could be kept
            raise ChatError(f"--store: {failure}")
    console.print(plain(chat_sentence("welcome"), "bold"))
    if options.corrections_dir is not None:
        session.tell("interactive_help", "bold", folder=options.corrections_dir)
    state = session.manager.state(session.cid)
    if state.turns:  # a conversation resumed from the store
        session.tell("resumed", "dim", cid=session.cid, state=state.state.value,
                     last=state.last_response or "-")
    else:
        session.show_conversation()
    return session


def _accept_undecodable_input() -> None:
    """Read bytes that are not UTF-8 as escapes, so the session can refuse the line
    instead of the read raising."""
    reconfigure = getattr(sys.stdin, "reconfigure", None)
    if reconfigure is not None:
        try:
            reconfigure(errors="surrogateescape")
        except (ValueError, OSError):
            pass


def chat_loop(session: ChatSession, read: Callable[[str], str] | None = None) -> int:
    """Read and handle lines until /quit or end of input. When input is not a terminal
    (a script pipes lines in), each line is echoed so the transcript reads like a chat.
    Returns the exit code: 0, 1 when turns could not be saved, 130 after Ctrl-C in a turn."""
    interactive = sys.stdin.isatty() and read is None
    if read is None:
        _accept_undecodable_input()
    if interactive:
        try:
            import readline  # noqa: F401 - line editing and history for input()
        except ImportError:
            pass
    read = read or input
    prompt = chat_sentence("prompt")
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
    code = 0
    undecodable = 0
    while True:
        try:
            line = read(loading.prompt(prompt) if interactive else "")
            undecodable = 0
        except (EOFError, KeyboardInterrupt):
            session.console.print()
            break
        except UnicodeDecodeError:  # only when stdin could not take surrogateescape
            session.tell("invalid_utf8", "bold red")
            undecodable += 1
            if undecodable >= 100:  # the input is not text at all
                break
            continue
        if not interactive:
            session.console.print(plain(f"{prompt}{clean(line)}"))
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
            session.tell("interrupted", "bold red")
            code = INTERRUPTED
            break
        except Exception as error:  # a bug must not end the user's conversation
            where = log_internal_error(error, context=line)
            described = f"{type(error).__name__}: {clean(error, limit=80)}"
            if where is not None:
                session.tell("internal_error", "bold red", error=described, log=where)
            else:
                session.tell("internal_error_no_log", "bold red", error=described)
    if live is not None:
        live.stop()
    code = max(code, session.finish())
    session.console.print(plain(chat_sentence("bye"), "dim"))
    return code
