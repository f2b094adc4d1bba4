"""`dialog-agent demo-video [--out DIR]`: write a short pointing video and its detections
file to try `dialog-agent chat --video` with (dialog_agent/perception/video/demo.py)."""
from __future__ import annotations

import argparse

from cli.errors import CliError


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "demo-video", help="write a demo pointing video (and its detections) for chat --video",
        description="Write an 8-second video of a drawn hand pointing at a cup and then at a "
        "bottle, with a per-frame detections file, and print the chat command that plays it "
        "(needs the vision extra: opencv, mediapipe).")
    parser.add_argument("--out", metavar="DIR", default=".",
                        help="folder for demo_pointing.mp4 and demo_detections.json "
                        "(default: the current folder)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from dialog_agent.chat.safe_text import clean

    try:
        import cv2  # noqa: F401
    except ImportError:
        raise CliError("the demo video needs OpenCV: pip install -e \".[vision]\"") from None
    from dialog_agent.perception.video.demo import write_demo_video

    try:
        video, detections = write_demo_video(args.out)
    except OSError as error:
        raise CliError(clean(f"--out {args.out}: {error.strerror or error}")) from None
    except RuntimeError as error:
        raise CliError(clean(error)) from None
    print(f"wrote {clean(video)} and {clean(detections)}")
    print(f"try: dialog-agent chat --video {clean(video)} --detections {clean(detections)}")
    return 0
