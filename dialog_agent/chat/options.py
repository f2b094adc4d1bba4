"""What `dialog-agent chat` can be asked to do, as one typed value.

Why: the chat app is a library piece; the command line (or a test, or another front end)
fills in `ChatOptions` and hands it over, so the app knows nothing about argparse.
"""
from __future__ import annotations

from dataclasses import dataclass

from dialog_agent.clarifiers import ClarifierKind
from dialog_agent.dialog.state import DialogSettings
from dialog_agent.speech.defaults import DEFAULT_VOICE, MIN_CONFIDENCE

_DIALOG = DialogSettings()

DEFAULT_SCENE = "kitchen_table"


@dataclass(frozen=True)
class ChatOptions:
    """Options of one chat; the defaults are the command line's defaults."""

    scene: str | None = None  # a scene JSON file or a demo scene name; None: DEFAULT_SCENE or the domain's first
    model: str | None = None  # NLU model directory or embedded model name; None: the default
    domain: str | None = None  # a shipped domain or a domain file; None: the model's own
    clarifier: str = ClarifierKind.ATTRIBUTE.value  # a ClarifierKind value
    clip_model: str | None = None
    clip_pretrained: str | None = None  # an open_clip tag or a local weights file
    store: str | None = None  # SQLite file or postgresql:// URL for the conversations
    conversation: str | None = None  # id to start or resume (with store)
    confirm: bool = _DIALOG.confirm
    max_rounds: int = _DIALOG.max_rounds
    pointing_window: float = _DIALOG.pointing_window_s  # seconds
    threads: int = 1  # CPU threads for the NLU (and CLIP)
    debug: bool = False  # after each turn, the NLU's hypotheses, the cache and the state
    corrections_dir: str | None = None  # `interactive`: where /correct saves; None: a plain chat
    # the scene picture and video perception (dialog_agent/chat/media.py)
    image_protocol: str = "auto"  # a terminal_image.CHOICES value; auto guesses from TERM
    picture_dir: str | None = None  # where the picture PNG goes; None: a new temporary folder
    video: str | None = None  # perceive pointing in this video file (not with camera)
    camera: int | None = None  # perceive pointing live from this camera index
    detections: str | None = None  # per-frame detections JSON for the video
    weights: str | None = None  # YOLO weights (.onnx) for the object detector
    # speech (dialog_agent/chat/speech_io.py)
    speech: bool = False  # listen on the microphone instead of reading typed lines
    audio: tuple[str, ...] = ()  # WAV files said one after the other, instead of typing
    say: bool = False  # speak the robot's replies
    voice: str = DEFAULT_VOICE  # espeak-ng voice for say
    min_confidence: float = MIN_CONFIDENCE  # heard words less sure than this are asked again
