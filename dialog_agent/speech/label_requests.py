"""Requests about the objects a robot's perception reports (the COCO labels), as lines for
the domain language model.

Why: the generator's requests name EPIC kitchen nouns; a COCO label (what a detector
reports: "cell phone", "fork", "teddy bear") turns up in them only when the generator
happens to sample it, so the recognizer gives it little weight after "bring me the". Here
every label gets the generator's own carry clauses ("give me {x}", "hand me {x}", ...) and
its any-object verbs ("take", "wash", "lift", ...) once each, with the generator's
determiners taking turns, so each label is as expected as any kitchen noun.
"""
from __future__ import annotations

from itertools import cycle

from dialog_agent.labels import COCO_LABELS

_DETERMINERS = ("the", "that", "this", "my")


def label_request_lines() -> list[str]:
    """About 45 lines per label: carry clauses and verb + determiner + label."""
    from nlu_data.language import language

    table = language()
    clauses = [str(clause) for clause in table["carry_clauses"]]
    verbs = [str(verb) for verb in table["any_object_verbs"]]
    determiners = cycle(_DETERMINERS)
    lines: list[str] = []
    for label in COCO_LABELS:
        lines += [clause.format(x=f"{next(determiners)} {label}") for clause in clauses]
        lines += [f"{verb} {next(determiners)} {label}" for verb in verbs]
    return lines
