"""What people say to the robot besides requests, as lines for the domain language model:
the answers to its questions ("the green one", "the one on the left", "yes"), and the turns
the dialog takes without a request: small talk ("thank you", "good job"), "never mind",
and corrections after a call ("no, the other one").

Why: the generator writes requests, not these, so without them the recognizer hears "the
green one" as some request ("battery once") and "thank you" as "sag to". The words are the
ones the dialog acts on: the attribute clarifier's, the yes/no/cancel and correction words
of prompts/dialog.yaml and the small talk of data/utterance_parts.yaml, so the recognizer
learns exactly what the dialog can act on.
"""
from __future__ import annotations

from itertools import product
from typing import TYPE_CHECKING, Iterable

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


def _dialog_list(*keys: str) -> list[str]:
    """The phrases of these lists of prompts/dialog.yaml, each once, as said and spelt by
    the recognizer (single spaces, no run-together forms)."""
    import prompts

    table = prompts.load("dialog")
    words = (" ".join(str(word).split()) for key in keys for word in table[key])
    return said_forms(word for word in words if word)


def dialog_words() -> list[str]:
    """The yes/no/cancel words the dialog acts on (prompts/dialog.yaml), each once, as the
    recognizer spells them."""
    return _dialog_list("yes_words", "no_words", "cancel_words")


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


def small_talk_lines() -> list[str]:
    """The small talk the dialog answers (data/utterance_parts.yaml `social`): each phrase
    alone and said to the robot ("thank you robot"); thanks also "... very much"."""
    from dialog_agent.dialog.utterance_parts import social_phrases

    lines: list[str] = []
    for kind, phrases in social_phrases().items():
        for phrase in said_forms(phrases):
            lines += [phrase, f"{phrase} robot"]
            if kind == "thanks" and phrase.endswith(("you", "thanks")):
                lines += [f"{phrase} very much", f"{phrase} so much"]
    return list(dict.fromkeys(lines))


def said_forms(phrases: Iterable[str]) -> list[str]:
    """`phrases` less the written run-together forms of another ("thankyou" beside "thank
    you", "nevermind" beside "never mind"): the recognizer should write the words said, and
    the dialog reads both."""
    phrases = list(dict.fromkeys(phrases))
    spaced = {phrase.replace(" ", "") for phrase in phrases if " " in phrase}
    return [phrase for phrase in phrases if " " in phrase or phrase not in spaced]


def correction_lines(domain: "Domain | None" = None) -> list[str]:
    """What a user says after a call on the wrong object, as the dialog reads it
    (prompts/dialog.yaml `correction_words`): "the other one", "no the other cup", "a
    different one", for every label of `domain` (default the kitchen)."""
    import prompts
    from dialog_agent.domains import load_domain

    # how each correction word is said before "one" (a word added to the list takes "the")
    determiners = {"other": "the", "wrong": "the", "different": "a", "another": ""}
    labels = list(load_domain(domain).labels)
    lines: list[str] = []
    for word in prompts.load("dialog")["correction_words"]:
        phrase = " ".join(f"{determiners.get(word, 'the')} {word}".split())
        for opener in ("", "no "):
            lines.append(f"{opener}{phrase} one")
            lines += [f"{opener}{phrase} {label}" for label in labels]
    return list(dict.fromkeys(lines))


def cancel_lines() -> list[str]:
    """The cancel words of the dialog (prompts/dialog.yaml): said with no question open
    too ("never mind": nothing to cancel then)."""
    return _dialog_list("cancel_words")


def turn_lines(domain: "Domain | None" = None, weight: int = 1) -> list[str]:
    """The small talk, the cancel words and the corrections as corpus lines: each small-talk
    line, cancel word and correction of "one" ("no the other one") `weight` times, each
    correction naming a label once: their scene-slot copies ("the other sceneobject", once
    per label) already make "the other" + an object in view as likely as the weighted lines."""
    corrections = correction_lines(domain)
    weighted = small_talk_lines() + cancel_lines() + [line for line in corrections if line.endswith(" one")]
    return weighted * weight + [line for line in corrections if not line.endswith(" one")]
