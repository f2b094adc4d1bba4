"""Requests of two parts for the language model, as the dialog reads them: two actions
("wash the knife and then put it in the sink") and two objects of one verb ("give me the
apple and the banana").

Why: the generator writes one request at a time, while the dialog splits a coordinated one
into its parts (dialog/utterance_parts.py, joined by the coordinators of
data/utterance_parts.yaml); without such lines the recognizer hears the join as other
words ("give me the apple at the banana", "wash the knife and banana put it in the
study"). The lines are made from the corpus's own requests, so their words stay the
generator's: a share of COMPOUND_SHARE of the requests for each kind, drawn with a seed.
"""
from __future__ import annotations

import random
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

COMPOUND_SHARE = 0.03  # of the requests, for each of the two kinds
SHORT_REQUEST = 7  # words at most of a part of a two-action line (people chain short ones)


def two_action_lines(requests: list[str], count: int, rng: random.Random) -> list[str]:
    """`count` lines of two short requests joined by a coordinator ("... and then ...")."""
    from dialog_agent.dialog.utterance_parts import coordinator_phrases

    short = [line for line in requests if len(line.split()) <= SHORT_REQUEST]
    joins = [phrase for phrase in coordinator_phrases() if phrase.startswith(("and", "then"))]
    if len(short) < 2 or not joins:
        return []
    return [f"{first} {rng.choice(joins)} {second}"
            for first, second in (rng.sample(short, 2) for _ in range(count))]


def two_object_lines(requests: list[str], count: int, rng: random.Random,
                     domain: "Domain | None" = None) -> list[str]:
    """`count` lines of a request naming one object, with a second one joined to it ("the
    apple" -> "the apple and the banana"; the second a label of `domain`)."""
    from dialog_agent.domains import load_domain
    from dialog_agent.speech.scene_slot import name_spans
    from dialog_agent.speech.spelling import words_of

    domain = load_domain(domain)
    labels = [" ".join(words_of(label)) for label in domain.labels]
    named = []
    for line in requests:
        words = line.split()
        spans = name_spans(words, domain)
        if len(spans) == 1:
            named.append((words, spans[0][1]))
    if not named or not labels:
        return []
    lines = []
    for words, end in rng.sample(named, min(count, len(named))):
        lines.append(" ".join(words[:end] + ["and", "the", rng.choice(labels)] + words[end:]))
    return lines


def compound_lines(requests: list[str], seed: int, domain: "Domain | None" = None) -> list[str]:
    """Two-action and two-object lines, COMPOUND_SHARE of `requests` each."""
    rng = random.Random(seed)
    count = int(len(requests) * COMPOUND_SHARE)
    return two_action_lines(requests, count, rng) + two_object_lines(requests, count, rng, domain)
