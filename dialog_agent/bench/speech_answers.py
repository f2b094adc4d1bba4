"""`bench speech --answers`: how well the answers to the robot's questions are heard, by
the request model and by the answer model the chat and the service switch to while a
question is open.

The answers: every yes/no/cancel word of the dialog (prompts/dialog.yaml) and a seeded
sample of the clarifier's answers (speech/answers.py: "the green one", "the cup on the
left"), each spoken by one voice/speed pair (they take turns), clean. An object an answer
names is in view (the scene slot hears its names), as it would be when the robot asks
about it. "exact" is the words heard exactly; "acted on" exact and above the confidence
gate, as the chat would act on it.
"""
from __future__ import annotations

import random

ANSWER_SAMPLE = 60  # clarifier answers besides the dialog's yes/no/cancel words


def spoken_answers(domain, seed: int) -> tuple[list[str], list[str]]:
    """The dialog's yes/no/cancel words, and ANSWER_SAMPLE of the clarifier's answers."""
    from dialog_agent.speech.answers import answer_lines, dialog_words

    dialog = dialog_words()
    others = [line for line in answer_lines(domain) if line not in dialog]
    return dialog, random.Random(seed).sample(others, min(ANSWER_SAMPLE, len(others)))


def answer_table(recognizer, domain, conditions, seed: int, limit: int | None = None) -> list[str]:
    """The markdown table: one row per model (requests, answers), all answers clean (the
    first `limit` of them)."""
    from dialog_agent.speech.audio import RATE
    from dialog_agent.speech.spelling import words_of
    from dialog_agent.speech.tts import synthesize
    from dialog_agent.speech.wer import edit_distance

    dialog, clarifier = spoken_answers(domain, seed)
    answers = (dialog + clarifier)[:limit]
    dialog_count = min(len(dialog), len(answers))
    lines = ["| heard with | answers | exact % | acted on (exact and sure) % | yes/no/cancel exact % | WER % |",
             "| --- | --- | --- | --- | --- | --- |"]
    audio = [synthesize(text, *conditions[n % len(conditions)], rate=RATE) for n, text in enumerate(answers)]
    for model, answering in (("request model", False), ("answer model", True)):
        exact = acted = dialog_exact = edits = words = 0
        for n, (text, spoken) in enumerate(zip(answers, audio)):
            reference = words_of(text)
            recognizer.add_labels([label for label in domain.labels if set(words_of(label)) <= set(reference)])
            heard = recognizer.transcribe(spoken, answering=answering)
            wrong = edit_distance(reference, heard.text.split())
            edits, words = edits + wrong, words + len(reference)
            exact += not wrong
            acted += not wrong and not heard.unsure
            dialog_exact += not wrong and n < dialog_count
        total = len(answers)
        lines.append(f"| {model} | {total} | {100 * exact / total:.1f} | {100 * acted / total:.1f} | "
                     f"{100 * dialog_exact / max(dialog_count, 1):.1f} | {100 * edits / max(words, 1):.1f} |")
    return lines
