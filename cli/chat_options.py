"""The chat's command-line flags for the scene picture and for video perception (issue 13
item 7), kept apart from cli/cmd_chat.py so the chat's other options stay readable. They
fill the matching `ChatOptions` fields, whose defaults they use; dialog_agent/chat/media.py
checks and opens them."""
from __future__ import annotations

import argparse

from dialog_agent.chat.options import ChatOptions
from dialog_agent.flag_ranges import MAX_CAMERA, int_in
from dialog_agent.speech.confidence_flag import add_confidence_option


def add_picture_and_video_options(parser: argparse.ArgumentParser) -> None:
    from dialog_agent.chat.terminal_image import CHOICES

    parser.add_argument("--image-protocol", choices=CHOICES, default=ChatOptions.image_protocol,
                        help="how the scene picture is shown: inline with the kitty, iTerm2 or "
                        "sixel protocol, or none (a PNG path; /show opens it). auto guesses "
                        "from TERM/TERM_PROGRAM (default: %(default)s)")
    parser.add_argument("--picture-dir", metavar="DIR", default=ChatOptions.picture_dir,
                        help="write the scene picture PNG here (default: a new temporary folder)")
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--video", metavar="FILE", default=ChatOptions.video,
                        help="perceive pointing in this video file (vision extra) instead of /point")
    source.add_argument("--camera", type=int_in(0, MAX_CAMERA), metavar="N", default=ChatOptions.camera,
                        help="perceive pointing live from camera N (vision extra)")
    parser.add_argument("--detections", metavar="FILE", default=ChatOptions.detections,
                        help="with --video: per-frame object detections JSON "
                        "(see dialog_agent/perception/video/detectors.py)")
    parser.add_argument("--weights", metavar="FILE", default=ChatOptions.weights,
                        help="with --video/--camera: YOLO weights (.onnx) for the object detector")


def add_speech_options(parser: argparse.ArgumentParser) -> None:
    """--speech, --audio, --say, --voice, --min-confidence (issue 23);
    dialog_agent/chat/speech_io.py runs them."""
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--speech", action="store_true",
                        help="listen on the microphone (needs PortAudio and a sound card); "
                        "each utterance is shown as heard and said to the robot")
    source.add_argument("--audio", nargs="+", metavar="FILE.wav", default=ChatOptions.audio,
                        help="say these recordings one after the other (any rate/channels), "
                        "then end the chat")
    parser.add_argument("--say", action="store_true",
                        help="speak the robot's replies with espeak-ng")
    parser.add_argument("--voice", default=ChatOptions.voice,
                        help="espeak-ng voice for --say (default: %(default)s)")
    add_confidence_option(parser, ChatOptions.min_confidence)

