"""Speech recognition: pocketsphinx with the domain language model (domain_lm) and the
labels the perception reports, added as words at run time.

Why the padding: a recording (or a synthesised request) that starts right at its first
word loses that word, because the decoder's noise and cepstral-mean estimates need some
frames before speech; 0.3 s on each side, of noise at the recording's own floor, gives
them those frames. The padding is pink noise (its power falls with frequency, as a quiet
room's does): white noise is heard by the acoustic model as a fricative ("us", "if", "for"
after the request, "sieve" for "give"). A word the decoder still places mostly in the
padding is dropped: the padding is ours, not the speaker's.
"""
from __future__ import annotations

import re
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

import numpy as np

from dialog_agent.speech.audio import RATE, Audio, to_pcm16
from dialog_agent.speech.defaults import MIN_CONFIDENCE
from dialog_agent.speech.domain_lm import DomainModel, domain_models, model_paths, read_cmu, words_of
from dialog_agent.speech.errors import SpeechUnavailable
from dialog_agent.speech.scene_slot import SLOTS, scene_names

PAD_SECONDS = 0.3
PAD_NOISE = 1e-4  # the padding's (and dither's) level: about -80 dBFS
MIN_SPEECH_RMS = 1e-3  # quieter than this (-60 dBFS) is silence: nothing to decode
ANSWER_SEARCH = "answers"  # the decoder's search of the answer model
FRAME = RATE // 100  # pocketsphinx's frames are 10 ms
_VARIANT = re.compile(r"\(\d+\)$")


@dataclass(frozen=True)
class Transcript:
    """What was heard: the words ("" when nothing), the audio length and decoding time, and
    how sure the recognizer is of them: `confidence` is the lowest posterior probability of
    a word of the best path (1.0 when no word), because one misheard word ("feel" for "peel")
    is enough to make the robot do the wrong thing; `unsure` when it is below the
    recognizer's `min_confidence`."""

    text: str
    audio_seconds: float
    decode_seconds: float
    confidence: float = 1.0
    unsure: bool = False

    @property
    def heard(self) -> bool:
        return bool(self.text)


class Recognizer:
    """One pocketsphinx decoder with the model of one domain; `add_labels` tells it the objects in
    view (their words are learnt, their names expected: scene_slot.py), `transcribe(audio)`
    decodes one utterance."""

    def __init__(self, model: DomainModel | None = None, announce=None, domain=None,
                 min_confidence: float = MIN_CONFIDENCE, answers: DomainModel | None = None) -> None:
        """`domain` (a Domain, a shipped name or a file; default the kitchen): whose
        language models are loaded (built first when not cached) and whose labels' names the
        scene slot says: the request model, and the answer model heard while a question is
        open (`transcribe(..., answering=True)`); `model` and `answers` replace that domain's
        cached ones (tests: `model` alone has no answer model, answers are heard with it); a
        transcript whose confidence is below `min_confidence` is `unsure` (0: never)."""
        if not 0.0 <= min_confidence <= 1.0:
            raise ValueError(f"min_confidence must be between 0 and 1, not {min_confidence}")
        self.min_confidence = min_confidence
        try:
            from pocketsphinx import Decoder
        except ImportError:
            raise SpeechUnavailable("pocketsphinx is not installed (pip install pocketsphinx)") from None
        from dialog_agent.domains import load_domain

        self._domain = load_domain(domain)
        if model is None:
            model, cached_answers = domain_models(announce=announce, domain=self._domain)
            answers = answers or cached_answers
        acoustic, cmu_file = model_paths()
        self._decoder = Decoder(hmm=str(acoustic), lm=str(model.arpa),
                                dict=str(model.dictionary), loglevel="FATAL")
        self._answer_search: str | None = None
        if answers is not None:  # the same words (the same corpus lines), weighted for answers
            self._decoder.add_lm_file(ANSWER_SEARCH, str(answers.arpa))
            self._answer_search = ANSWER_SEARCH
        self._initial_mean = self._decoder.get_cmn(False)
        self._cmu_file = cmu_file
        self._cmu: dict[str, list[str]] | None = None
        self._dictionary = model.dictionary.read_text(encoding="utf-8")
        self._learnt: list[str] = []  # dictionary lines of the words add_labels added
        self._scene: dict[str, list[str]] = {}  # slot -> the names its pronunciations say

    def knows(self, word: str) -> bool:
        return self._decoder.lookup_word(word) is not None

    def add_labels(self, labels: Iterable[str]) -> list[str]:
        """The objects in view now: add the words of their labels that the recognizer does
        not know (CMU pronunciation, else eSpeak's) and expect their names until the next
        call; returns the words added."""
        labels = list(labels)
        added = []
        for label in labels:
            for word in words_of(label):
                if self.knows(word):
                    continue
                phones = self._phones(word)
                if phones:
                    self._decoder.add_word(word, phones, True)
                    self._learnt.append(f"{word} {phones}")
                    added.append(word)
        self._expect(scene_names(labels, self._domain))
        return added

    def _phones(self, word: str) -> str:
        known = self._decoder.lookup_word(word)
        if known:
            return known
        if self._cmu is None:
            self._cmu = read_cmu(self._cmu_file)
        return (self._cmu.get(word) or [""])[0] or _espeak_phones(word)

    def _expect(self, names: dict[str, list[str]]) -> None:
        """Make each slot's pronunciations these names (the dictionary is reloaded: a few
        ms); of names that sound the same the first (the label's) is kept."""
        scene: dict[str, list[str]] = {}
        lines = []
        for slot, words in names.items():
            spoken: dict[str, str] = {}  # phones -> name
            for name in words:
                phones = [self._phones(w) for w in name.split()]
                if all(phones):
                    spoken.setdefault(" ".join(phones), name)
            scene[slot] = list(spoken.values())
            lines += [f"{slot}{f'({n + 1})' if n else ''} {phones}" for n, phones in enumerate(spoken)]
        if scene == self._scene:
            return
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "scene.dict"
            path.write_text(self._dictionary + "".join(f"{line}\n" for line in self._learnt + lines),
                            encoding="utf-8")
            self._decoder.load_dict(str(path))
        self._scene = scene

    def transcribe(self, audio: Audio, answering: bool = False) -> Transcript:
        """The words in `audio` (16 kHz mono); "" for silence or noise without words.
        `answering`: a question of the robot is open, so the answer model hears it (people
        answer "yes", "the green one"; a new request is still heard, a little less well)."""
        if audio.rate != RATE:
            raise ValueError(f"the recognizer takes {RATE} Hz audio, not {audio.rate} Hz")
        started = time.perf_counter()
        samples = audio.samples
        if len(samples) == 0 or float(np.sqrt(np.mean(samples.astype(np.float64) ** 2))) < MIN_SPEECH_RMS:
            return Transcript("", audio.seconds, time.perf_counter() - started)
        rng = np.random.default_rng(0)  # the same audio always gives the same words
        level, pad = noise_floor(samples), int(PAD_SECONDS * RATE)
        padded = np.concatenate([room_tone(rng, samples, pad, level), samples,
                                 room_tone(rng, samples, pad, level)]).astype(np.float32)
        padded += rng.normal(0.0, PAD_NOISE, len(padded)).astype(np.float32)
        self._decoder.activate_search(self._answer_search if answering else None)
        self._decoder.reinit_feat()  # no carry-over from the last utterance (noise estimate)
        self._decoder.set_cmn(self._initial_mean)  # (nor cepstral mean)
        self._decoder.start_utt()
        self._decoder.process_raw(to_pcm16(padded), False, True)
        self._decoder.end_utt()
        words, posteriors = self._recorded_words(pad // FRAME, (pad + len(samples)) // FRAME)
        confidence = min(posteriors, default=1.0)
        return Transcript(" ".join(words), audio.seconds, time.perf_counter() - started,
                          confidence, bool(words) and confidence < self.min_confidence)

    def _recorded_words(self, first: int, last: int) -> tuple[list[str], list[float]]:
        """The best path's words, less fillers and those mostly outside frames [first, last),
        and the posterior probability of each word kept."""
        if self._decoder.hyp() is None:
            return [], []
        words, posteriors = [], []
        for segment in self._decoder.seg():
            word = _VARIANT.sub("", segment.word)
            if word.startswith(("<", "[", "+")):
                continue
            if word in SLOTS:  # sceneobject(3): the third name in view
                variant = _VARIANT.search(segment.word)
                word = self._scene[word][int(variant.group()[1:-1]) - 1 if variant else 0]
            length = segment.end_frame + 1 - segment.start_frame
            inside = min(segment.end_frame + 1, last) - max(segment.start_frame, first)
            if 2 * inside >= length:
                words.append(word)
                posteriors.append(float(segment.prob))
        return words_of(" ".join(words)), posteriors


def _quietest_frames(samples: np.ndarray, frame: int = 160) -> np.ndarray:
    """The quietest tenth of the recording's 10 ms frames (at least one), as rows."""
    frames = samples[:len(samples) // frame * frame].reshape(-1, frame)
    levels = np.sqrt(np.mean(frames.astype(np.float64) ** 2, axis=1))
    return frames[np.argsort(levels, kind="stable")[: max(1, len(levels) // 10)]]


def noise_floor(samples: np.ndarray) -> float:
    """The level of the quietest tenth of 10 ms frames (at least PAD_NOISE): the room the
    padding imitates, so a noisy recording is not padded with silence."""
    if len(samples) < FRAME:
        return PAD_NOISE
    quiet = _quietest_frames(samples).astype(np.float64)
    return max(PAD_NOISE, float(np.sqrt(np.mean(quiet ** 2, axis=1)).mean()))


def room_tone(rng: np.random.Generator, samples: np.ndarray, length: int, level: float) -> np.ndarray:
    """`length` samples of the recording's own background, its quietest frames drawn at
    random, when even its quietest frame is above PAD_NOISE (a microphone's room; human-style
    requests at 20 dB SNR: 32.4% -> 28.4% WER against pink noise); else (a synthesised or
    gated recording, digital silence between words) pink noise at `level`."""
    quiet = _quietest_frames(samples) if len(samples) >= FRAME else None
    if quiet is None or float(np.sqrt(np.mean(quiet[0].astype(np.float64) ** 2))) <= PAD_NOISE:
        return pink_noise(rng, length, level)
    return quiet[rng.integers(0, len(quiet), length // FRAME + 1)].reshape(-1)[:length]


def pink_noise(rng: np.random.Generator, length: int, level: float) -> np.ndarray:
    """`length` samples of 1/f noise with standard deviation `level` (a quiet room's hum)."""
    if length < 2:
        return np.zeros(length)
    spectrum = np.fft.rfft(rng.normal(0.0, 1.0, length))
    frequencies = np.fft.rfftfreq(length, 1 / RATE)
    frequencies[0] = frequencies[1]
    noise = np.fft.irfft(spectrum / np.sqrt(frequencies), length)
    return noise / (np.std(noise) + 1e-12) * level


def _espeak_phones(word: str) -> str:
    from dialog_agent.speech.pronounce import pronounce

    try:
        return pronounce(word)
    except SpeechUnavailable:
        return ""
