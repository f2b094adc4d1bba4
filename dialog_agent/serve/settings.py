"""The service's defaults and limits, declared once: the CLI, the app and the docs read them."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dialog_agent.speech.defaults import MIN_CONFIDENCE

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 5005
TOKEN_ENV = "DIALOG_AGENT_TOKEN"
LOOPBACK_HOSTS = frozenset({"127.0.0.1", "::1", "localhost"})

MAX_BODY_BYTES = 64 * 1024  # a perception update of a few hundred objects fits easily
MAX_AUDIO_BYTES = 4 * 1024 * 1024  # a WAV for one message: 2 min at 16 kHz mono, 20 s at 48 kHz stereo
MAX_AUDIO_SECONDS = 30.0  # one spoken command; longer is not one utterance
AUDIO_TYPES = frozenset({"audio/wav", "audio/x-wav", "audio/wave", "audio/vnd.wave"})
MAX_TEXT_CHARS = 1_000  # one spoken command; a longer "utterance" is a client bug
MAX_OBJECTS = 256
MAX_ATTRIBUTES = 16
MAX_ID = 2**31 - 1
CONVERSATION_ID_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.:\-]{0,63}$"
CONVERSATION_ID_RULE = "1-64 characters: letters, digits, _ . : - (starting with a letter or digit)"


@dataclass(frozen=True)
class ServeSettings:
    """How the app treats requests (limits and timeouts); every default is the one above.

    `lock_timeout_s`: how long a request waits for its conversation's lock before it is
    answered 409. `conflict_retries`: how often a turn is re-run on a fresh copy when another
    server changed the same conversation meanwhile (the store's version check refused it).
    """

    max_body_bytes: int = MAX_BODY_BYTES
    max_audio_bytes: int = MAX_AUDIO_BYTES
    max_audio_seconds: float = MAX_AUDIO_SECONDS
    min_confidence: float = MIN_CONFIDENCE  # heard words less sure than this are asked again
    lock_timeout_s: float = 5.0
    conflict_retries: int = 5
    token: str | None = None
    cors_origins: tuple[str, ...] = ()
    model_name: str = ""
    store_name: str = ""
    domain: Any = None  # the Domain served (its demo scenes); None: the kitchen
