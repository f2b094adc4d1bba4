"""`bench speech --answers`: how well what people say to the robot besides requests is
heard, by the request model and by the answer model the chat and the service switch to
while a question is open.

Two sets, each spoken by one voice/speed pair per utterance (they take turns), clean:
- the answers: every yes/no/cancel word of the dialog (prompts/dialog.yaml) and a seeded
  sample of the clarifier's answers (speech/answers.py: "the green one", "the cup on the
  left");
- the turns without a request: a seeded sample of the small talk ("thank you", "good job")
  and of the corrections after a call ("no the other one") the dialog acts on.
An object an utterance names is in view (the scene slot hears its names), as it would be
when the robot asks about it. "exact" is the words heard exactly; "acted on" exact and let
through by the confidence gate (speech/gate.py), as the chat would act on it.
"""
from __future__ import annotations

import random
from dataclasses import dataclass

ANSWER_SAMPLE = 60  # clarifier answers besides the dialog's yes/no/cancel words
TURN_SAMPLE = 40  # small-talk phrases, and as many corrections


def spoken_answers(domain, seed: int) -> tuple[list[str], list[str]]:
    """The dialog's yes/no/cancel words, and ANSWER_SAMPLE of the clarifier's answers."""
    from dialog_agent.speech.answers import answer_lines, dialog_words

    dialog = dialog_words()
    others = [line for line in answer_lines(domain) if line not in dialog]
    return dialog, random.Random(seed).sample(others, min(ANSWER_SAMPLE, len(others)))


def spoken_turns(domain, seed: int) -> tuple[list[str], list[str]]:
    """TURN_SAMPLE of the small talk, and TURN_SAMPLE of the corrections."""
    from dialog_agent.speech.answers import correction_lines, small_talk_lines

    rng = random.Random(seed)
    talk, corrections = small_talk_lines(), correction_lines(domain)
    return (rng.sample(talk, min(TURN_SAMPLE, len(talk))),
            rng.sample(corrections, min(TURN_SAMPLE, len(corrections))))


@dataclass
class _Heard:
    """How one model heard a set: per utterance, exact and acted on; words and edits."""

    exact: list[bool]
    acted: list[bool]
    edits: int
    words: int


def _hear(recognizer, domain, texts: list[str], audio: list, answering: bool) -> _Heard:
    from dialog_agent.speech.gate import acted_on
    from dialog_agent.speech.spelling import words_of
    from dialog_agent.speech.wer import edit_distance

    heard = _Heard([], [], 0, 0)
    for text, spoken in zip(texts, audio):
        reference = words_of(text)
        recognizer.add_labels([label for label in domain.labels if set(words_of(label)) <= set(reference)])
        transcript = recognizer.transcribe(spoken, answering=answering)
        wrong = edit_distance(reference, transcript.text.split())
        heard.exact.append(not wrong)
        heard.acted.append(not wrong and acted_on(transcript.text, transcript.unsure))
        heard.edits += wrong
        heard.words += len(reference)
    return heard


def _percent(flags: list[bool]) -> str:
    return f"{100 * sum(flags) / max(len(flags), 1):.1f}"


def answer_table(recognizer, domain, conditions, seed: int, limit: int | None = None) -> list[str]:
    """Two markdown tables, one row per model (requests, answers): the answers, then the
    turns without a request (the first `limit` of each set)."""
    from dialog_agent.speech.audio import RATE
    from dialog_agent.speech.tts import synthesize

    def spoken(texts: list[str]) -> list:
        return [synthesize(text, *conditions[n % len(conditions)], rate=RATE) for n, text in enumerate(texts)]

    dialog, clarifier = spoken_answers(domain, seed)
    answers = (dialog + clarifier)[:limit]
    talk, corrections = spoken_turns(domain, seed)
    turns = (talk + corrections)[:limit]
    answer_audio, turn_audio = spoken(answers), spoken(turns)
    first, second = min(len(dialog), len(answers)), min(len(talk), len(turns))
    lines = ["| heard with | answers | exact % | acted on (exact, through the gate) % | yes/no/cancel exact % | WER % |",
             "| --- | --- | --- | --- | --- | --- |"]
    models = (("request model", False), ("answer model", True))
    for model, answering in models:
        heard = _hear(recognizer, domain, answers, answer_audio, answering)
        lines.append(f"| {model} | {len(answers)} | {_percent(heard.exact)} | {_percent(heard.acted)} | "
                     f"{_percent(heard.exact[:first])} | {100 * heard.edits / max(heard.words, 1):.1f} |")
    lines += ["", "| heard with | turns without a request | exact % | acted on % | small talk exact % | "
              "corrections exact % | WER % |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for model, answering in models:
        heard = _hear(recognizer, domain, turns, turn_audio, answering)
        lines.append(f"| {model} | {len(turns)} | {_percent(heard.exact)} | {_percent(heard.acted)} | "
                     f"{_percent(heard.exact[:second])} | {_percent(heard.exact[second:])} | "
                     f"{100 * heard.edits / max(heard.words, 1):.1f} |")
    return lines
