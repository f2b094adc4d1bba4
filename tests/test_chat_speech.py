"""The chat by voice: `chat --audio` plays a clarification dialog from WAV files (what was
heard is shown as the user's line, nothing heard is "Sorry, I did not catch that." and never
reaches the NLU), `--say` speaks the replies, `--speech` listens on a stream; without
PortAudio or an espeak voice each says so in one line and the chat goes on."""
from dataclasses import replace

from rich.console import Console

import prompts
from dialog_agent.chat.app import chat_loop
from dialog_agent.chat.options import ChatOptions
from dialog_agent.chat.session import ChatSession
from dialog_agent.chat.speech_io import speech_front
from dialog_agent.clarifiers import make_clarifier
from dialog_agent.scenes import demo_scene_path
from dialog_agent.speech import mic
from dialog_agent.speech.errors import SpeechUnavailable
from dialog_agent.speech.mic import Microphone
from dialog_agent.speech.tts import open_player
from dialog_fakes import FakeNLU
from speech_support import FakeStream, recognizer, spoken, write_silence, write_spoken

NOT_CAUGHT = prompts.sentence("speech", "not_caught")


def _session(**options):
    console = Console(record=True, width=120, color_system=None)
    nlu = FakeNLU()
    session = ChatSession(console, demo_scene_path("kitchen_table"), nlu, make_clarifier("attribute"),
                          **options)
    return session, console, nlu


def test_chat_audio_plays_a_clarification_dialog_from_wav_files(tmp_path):
    files = (str(write_spoken(tmp_path / "1.wav", "bring me that")),
             str(write_silence(tmp_path / "2.wav")),
             str(tmp_path / "3.wav"),
             str(write_spoken(tmp_path / "4.wav", "the green one")))
    (tmp_path / "3.wav").write_bytes(b"not a wav")
    session, console, nlu = _session()  # the demo scene points at both cups
    played = []
    read = speech_front(session, ChatOptions(audio=files, say=True), play=played.append,
                        recognizer=recognizer())
    assert chat_loop(session, read) == 0
    text = console.export_text()
    assert "you> bring me that" in text and "robot> Which cup do you mean?" in text
    assert NOT_CAUGHT in text and "3.wav: not a WAV file" in text
    assert "you> the green one" in text and "carry #cup" in text
    assert "grounded object: #4 cup (green)" in text
    assert {source.split("|")[2].strip() for source in nlu.calls} == {"bring me that"}
    assert len(played) == 3  # the question, "Sorry, I did not catch that.", "Okay."


class DoubtingRecognizer:
    """The tests' recognizer, but unsure of the first `doubts` utterances it hears."""

    def __init__(self, doubts: int = 1) -> None:
        self.inner, self.heard, self.doubts = recognizer(answers=True), 0, doubts

    def add_labels(self, labels):
        return self.inner.add_labels(labels)

    def transcribe(self, audio, answering=False):
        from dataclasses import replace

        transcript = self.inner.transcribe(audio, answering)
        self.heard += 1
        return replace(transcript, confidence=0.05, unsure=True) if self.heard <= self.doubts else transcript


def test_words_heard_unsure_are_shown_asked_again_and_never_reach_the_nlu(tmp_path):
    files = tuple(str(write_spoken(tmp_path / f"{n}.wav", "bring me that")) for n in (1, 2))
    session, console, nlu = _session()
    played = []
    read = speech_front(session, ChatOptions(audio=files, say=True), play=played.append,
                        recognizer=DoubtingRecognizer())
    assert chat_loop(session, read) == 0
    text = console.export_text()
    unsure = prompts.sentence("speech", "unsure")
    assert 'heard "bring me that" (not sure: confidence 0.05)' in text and unsure in text
    assert text.index(unsure) < text.index("you> bring me that")
    assert len(nlu.calls) == 1 and "robot> Which cup do you mean?" in text
    assert len(played) == 2  # "please say it again", then the question


def test_small_talk_heard_unsure_is_answered_not_asked_again(tmp_path):
    """The gate stops unsure words from being acted on; small talk only gets a reply."""
    files = (str(write_spoken(tmp_path / "1.wav", "good job")),)
    session, console, nlu = _session()
    read = speech_front(session, ChatOptions(audio=files), recognizer=DoubtingRecognizer())
    assert chat_loop(session, read) == 0
    text = console.export_text()
    assert "you> good job" in text and "robot> " + prompts.load("dialog")["social"]["praise"] in text
    assert prompts.sentence("speech", "unsure") not in text and not nlu.calls


def test_after_two_unsure_readings_the_robot_asks_did_you_say_and_yes_acts_on_them(tmp_path):
    files = tuple(str(write_spoken(tmp_path / f"{n}.wav", text))
                  for n, text in enumerate(("bring me that", "bring me that", "yes")))
    session, console, nlu = _session()
    read = speech_front(session, ChatOptions(audio=files), recognizer=DoubtingRecognizer(doubts=2))
    assert chat_loop(session, read) == 0
    text = console.export_text()
    asked = prompts.sentence("speech", "confirm_heard", text="bring me that")
    assert text.count(prompts.sentence("speech", "unsure")) == 1 and asked in text
    assert text.index(asked) < text.index("you> bring me that") < text.index("robot> Which cup do you mean?")
    assert [source.split("|")[2].strip() for source in nlu.calls] == ["bring me that"]  # once, confirmed


def test_no_to_did_you_say_asks_again_and_the_next_request_is_heard_as_itself(tmp_path):
    files = tuple(str(write_spoken(tmp_path / f"{n}.wav", text))
                  for n, text in enumerate(("bring me that", "bring me that", "no", "the green one")))
    session, console, nlu = _session()
    read = speech_front(session, ChatOptions(audio=files), recognizer=DoubtingRecognizer(doubts=2))
    assert chat_loop(session, read) == 0
    text = console.export_text()
    assert prompts.sentence("speech", "confirm_heard", text="bring me that") in text
    assert text.count(prompts.sentence("speech", "unsure")) == 2  # the first reading, then the "no"
    assert "you> no" not in text and "you> the green one" in text
    assert "bring me that" not in [source.split("|")[2].strip() for source in nlu.calls]


class RecordingRecognizer:
    """The tests' recognizer; records whether each utterance was heard as an answer."""

    def __init__(self) -> None:
        self.inner, self.answering = recognizer(), []

    def add_labels(self, labels):
        return self.inner.add_labels(labels)

    def transcribe(self, audio, answering=False):
        self.answering.append(answering)
        return self.inner.transcribe(audio, answering)


def test_an_utterance_after_a_question_is_heard_as_an_answer(tmp_path):
    files = (str(write_spoken(tmp_path / "1.wav", "bring me that")),
             str(write_spoken(tmp_path / "2.wav", "the green one")))
    session, console, _ = _session()
    hearing = RecordingRecognizer()
    read = speech_front(session, ChatOptions(audio=files), recognizer=hearing)
    assert chat_loop(session, read) == 0
    assert "robot> Which cup do you mean?" in console.export_text()
    assert hearing.answering == [False, True]  # the request, then the answer to the question


def test_a_spoken_confirmation_is_answered_yes_by_voice(tmp_path):
    """The answer model hears the short "yes" of a confirmation (the request model does not)."""
    files = tuple(str(write_spoken(tmp_path / f"{n}.wav", text))
                  for n, text in enumerate(("bring me that", "the green one", "yes")))
    session, console, _ = _session(confirm=True)
    read = speech_front(session, ChatOptions(audio=files), recognizer=recognizer(answers=True))
    assert chat_loop(session, read) == 0
    text = console.export_text()
    assert "robot> Do you mean the green cup?" in text and "you> yes" in text
    assert "grounded object: #4 cup (green)" in text


def test_thanks_and_a_correction_after_the_call_are_heard_and_answered(tmp_path):
    """After the call the user says "thank you" and then that it was the wrong cup: both are
    heard (no question is open: the request model) and the dialog takes them."""
    files = tuple(str(write_spoken(tmp_path / f"{n}.wav", text)) for n, text in
                  enumerate(("bring me that", "the green one", "thank you", "no the other one")))
    session, console, _ = _session()
    read = speech_front(session, ChatOptions(audio=files), recognizer=recognizer(answers=True))
    assert chat_loop(session, read) == 0
    text = console.export_text()
    assert "you> thank you" in text and "robot> " + prompts.load("dialog")["social"]["thanks"] in text
    assert "you> no the other one" in text
    assert text.index("grounded object: #4 cup (green)") < text.index("grounded object: #3 cup (red)")


class MicrophoneLike(FakeStream):
    """A stream that, like the microphone, can drop what it recorded while the robot spoke."""

    discarded = 0

    def discard_pending(self) -> None:
        self.discarded += 1


def test_chat_speech_listens_on_a_stream_and_drops_the_robots_own_voice():
    session, console, _ = _session()
    stream = MicrophoneLike(0.4, spoken("bring me that"), 1.0, spoken("the red one"), 0.6)
    read = speech_front(session, ChatOptions(speech=True), source=stream, recognizer=recognizer())
    chat_loop(session, read)
    text = console.export_text()
    assert "you> bring me that" in text and "grounded object: #3 cup (red)" in text
    assert stream.discarded == 3  # before each utterance and before the end of the stream


def test_no_portaudio_or_no_voice_is_one_line_and_the_chat_stays_typed(monkeypatch):
    def no_portaudio():
        raise SpeechUnavailable("PortAudio library not found: install the PortAudio system library")

    monkeypatch.setattr(mic, "import_sounddevice", no_portaudio)
    session, console, _ = _session()
    assert speech_front(session, ChatOptions(speech=True, say=True)) is None
    lines = [line for line in console.export_text().splitlines() if "PortAudio" in line]
    assert len(lines) == 2 and lines[0].startswith("No spoken replies")
    assert lines[1].startswith("No speech input") and session.speak is None
    session, console, _ = _session()
    assert speech_front(session, replace(ChatOptions(), say=True, voice="xx-nope"), play=print) is None
    assert console.export_text().strip().startswith("No spoken replies: no espeak-ng voice 'xx-nope'")


def test_player_and_microphone_without_portaudio_raise_one_line(monkeypatch):
    def no_portaudio():
        raise SpeechUnavailable("PortAudio library not found")

    monkeypatch.setattr(mic, "import_sounddevice", no_portaudio)
    for opener in (open_player, Microphone):
        try:
            opener()
        except SpeechUnavailable as error:
            assert "PortAudio" in str(error)
        else:
            raise AssertionError(f"{opener} opened without PortAudio")
