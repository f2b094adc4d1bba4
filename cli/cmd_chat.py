"""`dialog-agent chat`: talk to the robot in the terminal, pointing simulated by /point.

What the README's first command starts. Startup order matters: the scene is printed before
anything heavy is imported, and the NLU model (torch) loads in the background while the
user reads the scene and types the first request.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from cli.errors import CliError
from dialog_agent.clarifiers import CLARIFIER_KINDS, ClarifierKind
from dialog_agent.state import DialogSettings

_DEFAULTS = DialogSettings()

DEFAULT_SCENE = "kitchen_table"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "chat",
        help="interactive terminal dialog on a scene (the demo kitchen table by default)",
        description="Talk to the robot. Type requests; simulate pointing with /point ID..., "
        "see /help for the other commands.",
    )
    parser.add_argument("--scene", metavar="FILE|NAME", default=DEFAULT_SCENE,
                        help="scene JSON file or demo scene name (default: %(default)s)")
    parser.add_argument("--model", metavar="DIR",
                        help="NLU model directory (default: the embedded model)")
    parser.add_argument("--clarifier", choices=CLARIFIER_KINDS, default=ClarifierKind.ATTRIBUTE.value,
                        help="how clarifications are matched to objects (default: %(default)s)")
    parser.add_argument("--clip-model", metavar="NAME",
                        help="open_clip model name for --clarifier clip (default ViT-B-32)")
    parser.add_argument("--clip-pretrained", metavar="TAG|FILE",
                        help="open_clip pretrained tag (local cache) or a local weights file")
    parser.add_argument("--store", metavar="FILE",
                        help="save conversations in this SQLite file (and resume with "
                        "--conversation)")
    parser.add_argument("--conversation", metavar="ID",
                        help="conversation id to start or resume (with --store)")
    parser.add_argument("--confirm", action="store_true",
                        help='ask "Do you mean the red cup?" before a grounded call')
    parser.add_argument("--max-rounds", type=int, default=_DEFAULTS.max_rounds, metavar="N",
                        help="clarification rounds before the robot gives up (default: %(default)s)")
    parser.add_argument("--pointing-window", type=float, default=_DEFAULTS.pointing_window_s,
                        metavar="S", help="seconds after a question in which a new gesture "
                        "answers it (default: %(default)s)")
    parser.add_argument("--threads", type=int, default=1, metavar="N",
                        help="torch CPU threads for the NLU (default 1: fastest for one "
                        "sentence at a time)")
    parser.set_defaults(func=run)


def resolve_scene(value: str) -> Path:
    """A scene file path, or the name of a demo scene."""
    from dialog_agent.scenes import demo_scene_path, list_demo_scenes

    path = Path(value).expanduser()
    if path.is_file():
        return path
    if value in list_demo_scenes():
        return demo_scene_path(value)
    raise CliError(f"--scene {value}: no such file or demo scene "
                   f"(demo scenes: {', '.join(list_demo_scenes())})")


def check_model_dir(model_dir: str | None) -> str:
    """Fail fast (before loading anything) when the model directory is missing."""
    from dialog_agent.paths import EMBEDDED_NLU_DIR

    if model_dir is None:
        if not (EMBEDDED_NLU_DIR / "model.safetensors").is_file():
            raise CliError(f"the embedded NLU model is not built yet ({EMBEDDED_NLU_DIR}); "
                           "pass --model DIR")
        return "embedded model"
    if not Path(model_dir).is_dir():
        raise CliError(f"--model {model_dir}: no such directory")
    return model_dir


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from dialog_agent.chat import render
    from dialog_agent.perception.scene_file import SceneFileError, load_scene

    settings = DialogSettings(max_rounds=args.max_rounds, pointing_window_s=args.pointing_window)
    flags = {"max_rounds": ("--max-rounds", args.max_rounds),
             "pointing_window_s": ("--pointing-window", args.pointing_window)}
    for name, problem in settings.problems():
        flag, value = flags[name]
        raise CliError(f"{flag} {value}: {problem}")
    if args.conversation and not args.store:
        raise CliError("--conversation needs --store FILE (where the conversation is kept)")
    scene_path = resolve_scene(args.scene)
    try:
        scene = load_scene(scene_path)
    except SceneFileError as error:
        raise CliError(str(error)) from None
    where = check_model_dir(args.model)

    console = Console()
    # First the scene: the user reads it while the model loads.
    console.print(render.scene_table(scene.name, scene.objects, scene.pointing, scene.pointed,
                                     scene.image.name if scene.image else None))
    from dialog_agent.chat.app import build_session, chat_loop

    session = build_session(console, args, scene_path, where)
    return chat_loop(session)
