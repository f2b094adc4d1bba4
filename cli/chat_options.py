"""The chat's options for the scene picture and for video perception (issue 13 item 7),
kept apart from cli/cmd_chat.py so the chat's other options stay readable."""
from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from cli.errors import CliError


def add_picture_and_video_options(parser: argparse.ArgumentParser) -> None:
    from dialog_agent.chat.terminal_image import CHOICES

    parser.add_argument("--image-protocol", choices=CHOICES, default="auto",
                        help="how the scene picture is shown: inline with the kitty, iTerm2 or "
                        "sixel protocol, or none (a PNG path; /show opens it). auto guesses "
                        "from TERM/TERM_PROGRAM (default: %(default)s)")
    parser.add_argument("--picture-dir", metavar="DIR",
                        help="write the scene picture PNG here (default: a new temporary folder)")
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--video", metavar="FILE",
                        help="perceive pointing in this video file (vision extra) instead of /point")
    source.add_argument("--camera", type=int, metavar="N",
                        help="perceive pointing live from camera N (vision extra)")
    parser.add_argument("--detections", metavar="FILE",
                        help="with --video: per-frame object detections JSON "
                        "(see dialog_agent/perception/video/detectors.py)")
    parser.add_argument("--weights", metavar="FILE",
                        help="with --video/--camera: YOLO weights (.onnx) for the object detector")


def open_live(console: Any, args: argparse.Namespace) -> Any:
    """The video provider for --video/--camera (None without them); errors are one line."""
    if args.video is None and args.camera is None:
        if args.detections or args.weights:
            raise CliError("--detections and --weights need --video FILE or --camera N")
        return None
    if args.detections and args.weights:
        raise CliError("give --detections or --weights, not both")
    if args.camera is not None and args.camera < 0:
        raise CliError(f"--camera {args.camera}: expected a camera index >= 0")
    from dialog_agent.chat.live_perception import camera_or_file, open_video
    from dialog_agent.perception.video.detectors import DetectionsError
    from dialog_agent.perception.video.provider import VideoSourceError

    source, _ = camera_or_file(args.camera, args.video)
    option = f"--camera {args.camera}" if args.camera is not None else f"--video {args.video}"
    try:
        provider = open_video(source, detections=args.detections, weights=args.weights)
    except (VideoSourceError, DetectionsError) as error:
        raise CliError(f"{option}: {error}") from None
    import prompts

    what = f"camera {args.camera}" if args.camera is not None else f"video {args.video}"
    console.print(prompts.sentence("chat_ui", "live_source", source=what), style="dim",
                  highlight=False, markup=False, soft_wrap=True)
    return provider


def picture_view(console: Any, args: argparse.Namespace, session: Any, provider: Any) -> None:
    """Give the session its scene picture, and with a video its live perception."""
    from dialog_agent.chat import terminal_image
    from dialog_agent.chat.live_perception import LivePerception, attach_live, camera_or_file, use_provider
    from dialog_agent.chat.scene_view import SceneView, attach, file_scene_snapshot

    protocol = terminal_image.choose(args.image_protocol, os.environ, sys.stdout.isatty())
    if provider is None:
        snapshot = lambda: file_scene_snapshot(session)  # noqa: E731
    else:
        use_provider(session, provider)
        live = attach_live(session, LivePerception(session, provider,
                                                   camera_or_file(args.camera, args.video)[1]))
        snapshot = live.snapshot
    try:
        attach(session, SceneView(console, snapshot, protocol, args.picture_dir))
    except OSError as error:
        raise CliError(f"--picture-dir {args.picture_dir}: {error.strerror or error}") from None
