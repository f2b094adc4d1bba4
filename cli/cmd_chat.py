"""`dialog-agent chat`: talk to the robot in the terminal, pointing simulated by /point.

What the README's first command starts. Startup order matters: the scene is printed before
anything heavy is imported, and the NLU model (torch) loads in the background while the
user reads the scene and types the first request.
"""
from __future__ import annotations

import argparse
from dataclasses import fields
from pathlib import Path

from cli.chat_options import add_picture_and_video_options, add_speech_options
from cli.domain_option import add_domain_option
from cli.errors import CliError
from dialog_agent.chat.options import DEFAULT_SCENE, ChatOptions
from dialog_agent.clarifiers import CLARIFIER_KINDS, ClarifierKind
from dialog_agent.dialog.state import DialogSettings
from dialog_agent.flag_ranges import count, float_in, threads
from dialog_agent.paths import MODEL_HELP
from dialog_agent.stories.schema import MAX_ROUNDS, MAX_WINDOW_S


CHAT_EPILOG = ("With --store every turn is saved as it happens; what cannot be saved is "
               "said on that turn and written to FILE.unsaved-ID.json at the end (exit code 1; "
               "for a postgresql:// store, conversations.unsaved-ID.json in the temp folder). "
               "An internal error's traceback goes to $DIALOG_AGENT_LOG_DIR/chat-errors.log "
               "(default ~/.local/state/dialog-agent/chat-errors.log).")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "chat",
        help="interactive terminal dialog on a scene (the demo kitchen table by default)",
        description="Talk to the robot. Type requests; simulate pointing with /point ID..., "
        "see /help for the other commands.",
        epilog=CHAT_EPILOG,
    )
    add_chat_arguments(parser)
    parser.set_defaults(func=run, corrections_dir=None)


def add_chat_arguments(parser: argparse.ArgumentParser) -> None:
    """The chat's flags (shared with `dialog-agent interactive`)."""
    parser.add_argument("--scene", metavar="FILE|NAME", default=None,
                        help=f"scene JSON file or demo scene name (default: {DEFAULT_SCENE}, or the "
                        "first demo scene of the domain)")
    parser.add_argument("--model", default=None, metavar="DIR|NAME", help=MODEL_HELP)
    add_domain_option(parser, default_help="the model's own; without --model a shipped domain "
                      "runs on its own model")
    parser.add_argument("--clarifier", choices=CLARIFIER_KINDS, default=ClarifierKind.ATTRIBUTE.value,
                        help="how clarifications are matched to objects (default: %(default)s)")
    parser.add_argument("--clip-model", metavar="NAME",
                        help="open_clip model name for --clarifier clip (default ViT-B-32)")
    parser.add_argument("--clip-pretrained", metavar="TAG|FILE",
                        help="open_clip pretrained tag (local cache) or a local weights file")
    parser.add_argument("--store", metavar="FILE|URL",
                        help="save every turn in this SQLite file, or in PostgreSQL with a "
                        "postgresql://user@host/dbname URL (resume with --conversation; "
                        "see dialog-agent conversations)")
    parser.add_argument("--conversation", metavar="ID",
                        help="conversation id to start or resume (with --store)")
    parser.add_argument("--confirm", action="store_true",
                        help='ask "Do you mean the red cup?" before a grounded call')
    parser.add_argument("--max-rounds", type=count(1, MAX_ROUNDS), default=ChatOptions.max_rounds, metavar="N",
                        help="clarification rounds before the robot gives up (default: %(default)s)")
    parser.add_argument("--pointing-window", type=float_in(0, MAX_WINDOW_S, above=True), default=ChatOptions.pointing_window,
                        metavar="S", help="seconds after a question in which a new gesture "
                        "answers it (default: %(default)s)")
    parser.add_argument("--threads", type=threads(), default=ChatOptions.threads, metavar="N",
                        help="torch CPU threads for the NLU (default 1: fastest for one "
                        "sentence at a time)")
    parser.add_argument("--debug", action="store_true",
                        help="after each turn, show the NLU source line, the meaning, the ranked "
                        "beam hypotheses with scores and how one was chosen, the cache before "
                        "and after the clarifier and the state transition")
    add_picture_and_video_options(parser)
    add_speech_options(parser)


def resolve_scene(value: str | None, domain=None) -> Path:
    """A scene file path, or the name of a demo scene (of the domain); None: the default
    scene (the kitchen table, or the domain's first demo scene)."""
    from dialog_agent.scenes import list_demo_scenes
    from dialog_agent.scenes import resolve_scene as resolve

    if value is None:
        own = list_demo_scenes(domain) if domain is not None and domain.name != "kitchen" else []
        value = own[0] if own else DEFAULT_SCENE
    try:
        return resolve(value, domain)
    except ValueError as error:
        raise CliError(f"--scene {error}") from None


def chat_domain(args: argparse.Namespace):
    """The domain the chat serves, read before anything heavy (the model's card, or --domain)."""
    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.loading import served_domain

    try:
        return served_domain(args.model, args.domain)
    except CheckpointError as error:
        raise CliError(f"--domain {error}" if args.domain else str(error)) from None


def check_model_dir(model_dir: str | None, domain=None) -> str:
    """Fail fast (before loading anything) when the model directory is missing."""
    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.loading import domain_model
    from dialog_agent.paths import model_name, nlu_model_dir

    if model_dir is None and domain is not None and domain.name != "kitchen":
        try:
            return f"{domain.name} model ({domain_model(domain)})"
        except CheckpointError as error:
            raise CliError(str(error)) from None
    directory = nlu_model_dir(model_dir)
    if not directory.is_dir():
        raise CliError(f"--model {model_dir}: no such directory or embedded model "
                       "(embedded: minilm, scratch)" if model_dir is not None else
                       f"the embedded NLU model is missing ({directory}); pass --model DIR")
    return model_name(model_dir)


def run(args: argparse.Namespace) -> int:
    from dialog_agent.chat import render
    from dialog_agent.chat.safe_text import ChatConsole, clean
    from dialog_agent.perception.scene_file import SceneFileError, load_scene

    settings = DialogSettings(max_rounds=args.max_rounds, pointing_window_s=args.pointing_window)
    flags = {"max_rounds": ("--max-rounds", args.max_rounds),
             "pointing_window_s": ("--pointing-window", args.pointing_window)}
    for name, problem in settings.problems():
        flag, value = flags[name]
        raise CliError(f"{flag} {value}: {problem}")
    if args.conversation and not args.store:
        raise CliError("--conversation needs --store FILE|URL (where the conversation is kept)")
    domain = chat_domain(args)
    scene_path = resolve_scene(args.scene, domain)
    try:
        scene = load_scene(scene_path, domain)
    except (SceneFileError, OSError, ValueError, RecursionError) as error:
        raise CliError(clean(error, limit=300)) from None
    where = check_model_dir(args.model, domain)

    options = ChatOptions(**{f.name: getattr(args, f.name) for f in fields(ChatOptions)})
    from dialog_agent.chat.errors import ChatError
    from dialog_agent.chat.speech_io import check_audio_files, speech_front

    try:
        check_audio_files(options.audio)
    except ChatError as error:
        raise CliError(str(error), error.exit_code) from None
    from dialog_agent.chat.media import open_live, picture_view

    console = ChatConsole()
    try:
        provider = open_live(console, options)  # --video / --camera: one line, before loading
    except ChatError as error:
        raise CliError(str(error), error.exit_code) from None
    if provider is None:  # first the scene: the user reads it while the model loads
        console.print(render.scene_table(scene.name, scene.objects, scene.pointing,
                                         scene.pointed, scene.image.name if scene.image else None))
    from dialog_agent.chat.app import build_session, chat_loop

    try:
        session = build_session(console, options, scene_path, where, domain)
        picture_view(console, options, session, provider)
    except ChatError as error:
        raise CliError(str(error), error.exit_code) from None
    return chat_loop(session, speech_front(session, options))
