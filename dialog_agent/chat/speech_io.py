"""The chat's speech front end: `--audio FILE.wav ...` and `--speech` give the chat loop its
lines from recordings or the microphone, `--say` speaks the robot's replies.

Why a `read` function: `chat_loop(session, read)` already takes one, and echoes each line
it returns, so the user sees what was heard as the line the robot answers. Nothing heard
(silence, noise) is "Sorry, I did not catch that." and is never sent to the NLU; words the
recognizer is not sure of (`Transcript.unsure`) are shown and asked again, not acted on: a
robot that asks twice costs a turn, one that acts on "feel the banana" does the wrong thing
(small talk is let through: speech/gate.py). After CONFIRM_AFTER_UNSURE such readings in a
row the robot asks "Did you say ...?" of the last one instead: "yes" acts on those words,
"no" asks again, anything else is heard as itself. Without
PortAudio, a sound card or an espeak-ng voice, one line says so and the chat goes on typed
or in text.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable, Iterable, Iterator

from dialog_agent.chat.errors import ChatError
from dialog_agent.chat.options import ChatOptions
from dialog_agent.chat.safe_text import plain

Read = Callable[[str], str]


def _say(key: str, **fields: str) -> str:
    import prompts

    return prompts.sentence("speech", key, **fields)


def check_audio_files(files: Iterable[str]) -> None:
    """ChatError (one line) for a file that is not there, before anything loads."""
    for name in files:
        if not Path(name).is_file():
            raise ChatError(f"--audio {name}: no such file")


class SpokenReplies:
    """Speaks what the robot says (questions as they are; an API call as "Okay.")."""

    def __init__(self, voice) -> None:
        self.voice = voice

    def __call__(self, turn) -> None:
        self.say(_say("acting") if turn.kind == "api_call" else turn.text)

    def say(self, text: str) -> None:
        self.voice.say(text)


class SpeechReader:
    """A chat `read` function over utterances (Audio values, or a SpeechError for a bad
    recording, which is told and skipped); the end of the utterances ends the input."""

    def __init__(self, session, recognizer, audio: Iterator, replies: SpokenReplies | None,
                 before_listening: Callable[[], None] | None = None) -> None:
        self.session, self.recognizer, self.audio, self.replies = session, recognizer, audio, replies
        self.before_listening = before_listening  # the microphone drops the robot's own voice
        self.unsure_in_a_row = 0
        self.doubted: str | None = None  # words asked "Did you say ...?" of, until answered

    def _labels(self) -> list[str]:
        return [entry.label for entry in self.session.scene.objects]

    def _question_open(self) -> bool:
        """Has the robot asked something the next utterance answers ("the green one", "yes")?"""
        return self.session.manager.state(self.session.cid).state.awaiting

    def __call__(self, prompt: str = "") -> str:
        from dialog_agent.dialog.utterances import match_answer
        from dialog_agent.speech.defaults import CONFIRM_AFTER_UNSURE
        from dialog_agent.speech.errors import SpeechError
        from dialog_agent.speech.gate import acted_on
        from dialog_agent.speech.heard_line import unsure_heard

        while True:
            if self.before_listening is not None:
                self.before_listening()
            audio = next(self.audio, None)
            if audio is None:
                raise EOFError
            if isinstance(audio, SpeechError):  # a recording that is not a usable WAV
                self.session.console.print(plain(_say("audio_error", reason=str(audio)), "bold red"))
                continue
            self.recognizer.add_labels(self._labels())  # the words of what is in view now
            doubted, self.doubted = self.doubted, None
            transcript = self.recognizer.transcribe(
                audio, answering=doubted is not None or self._question_open())
            if doubted is not None:  # the answer to "Did you say ...?"
                answer, rest = match_answer(transcript.text)
                if answer == "yes" and not rest:
                    self.unsure_in_a_row = 0
                    return doubted
                if answer == "no" and not rest:
                    self._tell(_say("unsure"))
                    continue
            if acted_on(transcript.text, transcript.unsure):
                self.unsure_in_a_row = 0
                return transcript.text
            if not transcript.heard:
                self.doubted = doubted  # "Did you say ...?" stays open
                self._tell(_say("not_caught"))
                continue
            self.session.console.print(plain(unsure_heard(transcript.text, transcript.confidence), "dim"))
            self.unsure_in_a_row += 1
            if self.unsure_in_a_row >= CONFIRM_AFTER_UNSURE:
                self.doubted = transcript.text
                self._tell(_say("confirm_heard", text=transcript.text))
            else:
                self._tell(_say("unsure"))

    def _tell(self, text: str) -> None:
        """What the speech front end says itself, shown (and spoken with --say)."""
        self.session.console.print(plain(text, "bold cyan"))
        if self.replies is not None:
            self.replies.say(text)


def _recordings(console, files: Iterable[str]) -> Iterator:
    """Each file's Audio, or the SpeechError that says why it cannot be read."""
    from dialog_agent.speech.audio import read_wav
    from dialog_agent.speech.errors import SpeechError

    for name in files:
        console.print(plain(_say("audio_file", file=name), "dim"))
        try:
            yield read_wav(name)
        except SpeechError as error:
            yield error


def _microphone(console):
    """The utterances of the microphone, and its discard_pending; SpeechUnavailable
    (one line) without PortAudio or an input device."""
    from dialog_agent.speech.mic import Microphone, utterances

    microphone = Microphone()
    console.print(plain(_say("listening"), "bold"))

    def listen() -> Iterator:
        try:
            yield from utterances(microphone)
        finally:
            microphone.close()

    return listen(), microphone.discard_pending


def open_replies(console, options: ChatOptions, play=None) -> SpokenReplies | None:
    """The spoken replies `--say` asks for, or None (with one line why) when they cannot be."""
    if not options.say:
        return None
    from dialog_agent.speech.errors import SpeechError, SpeechUnavailable
    from dialog_agent.speech.tts import Voice, check_voice, open_player

    try:
        check_voice(options.voice)
        return SpokenReplies(Voice(play or open_player(), options.voice))
    except (SpeechError, SpeechUnavailable) as error:
        console.print(plain(_say("no_voice", reason=str(error)), "yellow"))
        return None


def speech_front(session, options: ChatOptions, play=None, source=None,
                 recognizer=None) -> Read | None:
    """The `read` function of a speech chat, or None for a typed one (after one line saying
    why, when speech was asked for but cannot run). Sets the session's spoken replies.
    `play`, `source` and `recognizer` replace the speaker, the microphone and the cached
    domain model's recognizer (tests)."""
    from dialog_agent.speech.errors import SpeechUnavailable

    console = session.console
    replies = open_replies(console, options, play)
    if replies is not None:
        session.speak = replies
    if not options.audio and not options.speech:
        return None
    try:
        from dialog_agent.speech.asr import Recognizer
        from dialog_agent.speech.mic import utterances

        before_listening = getattr(source, "discard_pending", None)
        if options.audio:  # the source first: no microphone is said before any wait
            audio = _recordings(console, options.audio)
        elif source is not None:
            audio = utterances(source)
        else:
            audio, before_listening = _microphone(console)
        recognizer = recognizer or Recognizer(  # hears the words of the domain served
            announce=lambda: console.print(plain(_say("building_lm"), "dim")),
            domain=getattr(session.nlu, "domain", None), min_confidence=options.min_confidence)
    except SpeechUnavailable as error:
        console.print(plain(_say("no_speech_input", reason=str(error)), "yellow"))
        return None
    return SpeechReader(session, recognizer, audio, replies, before_listening)
