"""What people answer to the robot's questions ("the green one", "the one on the left",
"yes"), as lines for the domain language model.

Why: the generator writes requests, not answers, so without these lines the recognizer
hears "the green one" as some request ("battery once"). The words are the ones the
attribute clarifier understands and the yes/no/cancel words of prompts/dialog.yaml, so the
recognizer learns exactly what the dialog can act on.
"""
from __future__ import annotations

from itertools import product
from typing import TYPE_CHECKING

from dialog_agent.clarifiers.colours import BASIC_COLOURS

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

_SIDES = ("left", "right", "top", "bottom", "front", "back")
_OPENERS = ("", "i mean ", "no ", "")  # "" twice: most answers start with the object


def _clarifier_words() -> tuple[list[str], list[str], list[str], list[str]]:
    from dialog_agent.clarifiers.attribute import MIDDLE_WORDS, ORDINALS, RELATION_WORDS
    from dialog_agent.clarifiers.colours import COLOUR_WORDS

    ordinals = [word for word in ORDINALS if word.isalpha()]
    return sorted(COLOUR_WORDS), sorted(RELATION_WORDS), ordinals, sorted(MIDDLE_WORDS)


def dialog_words() -> list[str]:
    """The yes/no/cancel words the dialog acts on (prompts/dialog.yaml), each once, as the
    recognizer spells them."""
    import prompts

    table = prompts.load("dialog")
    words = (" ".join(word.split()) for word in (*table["yes_words"], *table["no_words"], *table["cancel_words"]))
    return [word for word in dict.fromkeys(words) if word]


def answer_lines(domain: "Domain | None" = None, dialog_weight: int = 1) -> list[str]:
    """Answer phrases naming the labels of `domain` (default the kitchen), each once (for
    the kitchen about 2,700 lines), the yes/no/cancel words `dialog_weight` times each."""
    from dialog_agent.domains import load_domain

    colours, relations, ordinals, middles = _clarifier_words()
    labels = list(load_domain(domain).labels)
    lines: list[str] = []
    for opener, colour in product(_OPENERS, colours):
        lines += [f"{opener}the {colour} one", f"{opener}{colour}", f"{opener}the {colour} one please"]
    for colour, label in product(BASIC_COLOURS, labels):
        lines.append(f"the {colour} {label}")
    for opener, word in product(_OPENERS, relations):
        lines += [f"{opener}the {word} one", f"{opener}the {word} one please"]
    for side, label in product(_SIDES, labels):
        lines += [f"the one on the {side}", f"the {label} on the {side}"]
    for ordinal, side in product(ordinals, ("left", "right")):
        lines += [f"the {ordinal} one", f"the {ordinal} one from the {side}"]
    for middle in middles:
        lines += [f"the one in the {middle}", f"the {middle} one"]
    for colour in colours:
        lines += [f"not the {colour} one", f"not that one the {colour} one"]
    lines = list(dict.fromkeys(line for line in lines if line))
    dialog = dialog_words()
    return [line for line in lines if line not in dialog] + dialog * dialog_weight
