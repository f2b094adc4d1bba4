"""The chat's scene picture and video perception, opened from `ChatOptions`.

Why here and not in the CLI: what to open is decided by the options alone, so any front end
can do it. The option checks come first and raise `ChatError` (one line, naming the flag)
before anything heavy is imported, so the command line reports them before a model loads.
"""
from __future__ import annotations

import os
import sys
from typing import Any

from rich.console import Console

from dialog_agent.chat.errors import ChatError
from dialog_agent.chat.options import ChatOptions


def check_video_options(options: ChatOptions) -> None:
    """ChatError for --video/--camera/--detections/--weights that cannot go together."""
    if options.video is None and options.camera is None:
        if options.detections or options.weights:
            raise ChatError("--detections and --weights need --video FILE or --camera N")
        return
    if options.detections and options.weights:
        raise ChatError("give --detections or --weights, not both")
    if options.camera is not None and options.camera < 0:
        raise ChatError(f"--camera {options.camera}: expected a camera index >= 0")


def open_live(console: Console, options: ChatOptions) -> Any:
    """The video provider for --video/--camera (None without them); errors are one-line
    ChatErrors, raised before any model loads."""
    check_video_options(options)
    if options.video is None and options.camera is None:
        return None
    from dialog_agent.chat.live_perception import camera_or_file, open_video
    from dialog_agent.perception.video.detectors import DetectionsError
    from dialog_agent.perception.video.provider import VideoSourceError

    camera, video = options.camera, options.video
    source, _ = camera_or_file(camera, video)
    option = f"--camera {camera}" if camera is not None else f"--video {video}"
    try:
        provider = open_video(source, detections=options.detections, weights=options.weights)
    except (VideoSourceError, DetectionsError) as error:
        raise ChatError(f"{option}: {error}") from None
    import prompts

    what = f"camera {camera}" if camera is not None else f"video {video}"
    console.print(prompts.sentence("chat_ui", "live_source", source=what), style="dim",
                  highlight=False, markup=False, soft_wrap=True)
    if not options.detections and not options.weights:  # the video shows no objects
        console.print(prompts.sentence("chat_ui", "live_no_detector", option=option.split()[0]),
                      style="yellow", highlight=False, markup=False, soft_wrap=True)
    return provider


def picture_view(console: Console, options: ChatOptions, session: Any, provider: Any) -> None:
    """Give the session its scene picture, and with a video (`provider`) its live
    perception; ChatError when --picture-dir cannot be used."""
    from dialog_agent.chat import terminal_image
    from dialog_agent.chat.live_perception import LivePerception, attach_live, camera_or_file, use_provider
    from dialog_agent.chat.scene_view import SceneView, attach, file_scene_snapshot

    protocol = terminal_image.choose(options.image_protocol, os.environ, sys.stdout.isatty())
    if provider is None:
        snapshot = lambda: file_scene_snapshot(session)  # noqa: E731
    else:
        use_provider(session, provider)
        name = camera_or_file(options.camera, options.video)[1]
        live = attach_live(session, LivePerception(session, provider, name))
        snapshot = live.snapshot
    try:
        attach(session, SceneView(console, snapshot, protocol, options.picture_dir))
    except OSError as error:
        raise ChatError(f"--picture-dir {options.picture_dir}: "
                        f"{error.strerror or error}") from None
