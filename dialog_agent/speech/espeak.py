"""libespeak-ng through ctypes, from the espeakng-loader wheel (library + voice data).

Why ctypes: the wheel bundles the shared library and its data but no Python API, and a pip
install is all the README asks for; the handful of calls used here (initialise, choose a
voice and speed, synthesise into a callback, text to phonemes) are stable C API. The
library is process-global and not thread-safe, so every call holds one lock.
"""
from __future__ import annotations

import ctypes
import threading
from functools import lru_cache

import numpy as np

from dialog_agent.speech.defaults import DEFAULT_WPM
from dialog_agent.speech.errors import SpeechError, SpeechUnavailable

_SYNCHRONOUS = 2  # AUDIO_OUTPUT_SYNCHRONOUS: synthesise into our callback, no sound device
_CHARS_UTF8 = 1
_RATE, _CHARACTER_POSITION = 1, 1  # espeakRATE parameter; POS_CHARACTER
_PHONEME_SEPARATOR = ord("_") << 8  # phoneme names separated by "_", eSpeak's ASCII names
_CALLBACK = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(ctypes.c_short), ctypes.c_int,
                             ctypes.c_void_p)
_LOCK = threading.Lock()


class Espeak:
    """One initialised libespeak-ng: `synthesize(text, voice, wpm)` and `phonemes(word)`."""

    def __init__(self) -> None:
        try:
            import espeakng_loader
        except ImportError:
            raise SpeechUnavailable("espeak-ng is not installed (pip install espeakng-loader)") from None
        try:
            lib = ctypes.CDLL(espeakng_loader.get_library_path())
            data = espeakng_loader.get_data_path()
        except (OSError, RuntimeError) as error:
            raise SpeechUnavailable(f"espeak-ng cannot be loaded: {error}") from None
        lib.espeak_Initialize.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_char_p, ctypes.c_int]
        lib.espeak_SetVoiceByName.argtypes = [ctypes.c_char_p]
        lib.espeak_Synth.argtypes = [ctypes.c_char_p, ctypes.c_size_t, ctypes.c_uint, ctypes.c_int,
                                     ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p, ctypes.c_void_p]
        lib.espeak_TextToPhonemes.restype = ctypes.c_char_p
        lib.espeak_TextToPhonemes.argtypes = [ctypes.POINTER(ctypes.c_char_p), ctypes.c_int,
                                              ctypes.c_int]
        self.rate = lib.espeak_Initialize(_SYNCHRONOUS, 0, data.encode(), 0)
        if self.rate <= 0:
            raise SpeechUnavailable(f"espeak-ng could not start (no voice data in {data})")
        self._lib = lib
        self._chunks: list[np.ndarray] = []
        self._callback = _CALLBACK(self._collect)  # kept alive as long as the library holds it
        lib.espeak_SetSynthCallback(self._callback)
        self._voice: str | None = None

    def _collect(self, wav, count: int, events) -> int:
        if count > 0:
            self._chunks.append(np.ctypeslib.as_array(wav, shape=(count,)).copy())
        return 0  # go on

    def _use_voice(self, voice: str) -> None:
        if voice != self._voice:
            if self._lib.espeak_SetVoiceByName(voice.encode()) != 0:
                raise SpeechError(f"no espeak-ng voice {voice!r} (try en-us, en-us+klatt, en)")
            self._voice = voice

    def synthesize(self, text: str, voice: str = "en-us", wpm: int = DEFAULT_WPM) -> np.ndarray:
        """`text` spoken: int16 samples at `self.rate` Hz."""
        data = text.encode("utf-8")
        with _LOCK:
            self._use_voice(voice)
            self._lib.espeak_SetParameter(_RATE, int(wpm), 0)
            self._chunks = []
            self._lib.espeak_Synth(data, len(data) + 1, 0, _CHARACTER_POSITION, 0, _CHARS_UTF8,
                                   None, None)
            self._lib.espeak_Synchronize()
            chunks, self._chunks = self._chunks, []
        return np.concatenate(chunks) if chunks else np.zeros(0, np.int16)

    def phonemes(self, text: str, voice: str = "en-us") -> list[str]:
        """eSpeak's phoneme names for `text` (stress marks kept), e.g. "m'aI k r oU"."""
        with _LOCK:
            self._use_voice(voice)
            pointer = ctypes.c_char_p(text.encode("utf-8"))
            names: list[str] = []
            while pointer.value:
                result = self._lib.espeak_TextToPhonemes(ctypes.byref(pointer), _CHARS_UTF8,
                                                         _PHONEME_SEPARATOR)
                if not result:
                    break
                names += [name for name in result.decode().replace(" ", "_").split("_") if name]
        return names


@lru_cache(maxsize=1)
def espeak() -> Espeak:
    """The process's one libespeak-ng; SpeechUnavailable (one line) when there is none."""
    return Espeak()
