"""The dialog's words: reading short answers and phrasing what the robot says back.

Helpers of the dialog manager that look only at text and candidates, not at the state:
is an answer yes or no, a cancel, a correction; does the user's hint fit a candidate once
its describing words ("red", "left", "second") are set aside; and the question that names
the candidates left ("Which white bowl do you mean: the left one or the right one?").
Every word the robot says comes from `prompts/dialog.yaml`.
"""
from __future__ import annotations

import re
from typing import Sequence

import prompts
from dialog_agent.cache import SeenObject
from dialog_agent.clarifiers.attribute import (
    COLOUR_WORDS,
    FILLER_AFTER_COLOUR,
    FILLERS,
    MIDDLE_WORDS,
    ORDINALS,
    RELATION_WORDS,
)
from dialog_agent.decision import hint_matches
from dialog_agent.lexicon import lexicon_of
from dialog_agent.nlu_io import ApiCall
from dialog_agent.dialog.scope import has_action_word, words_of


def dialog_sentence(key: str, **fields: str) -> str:
    """The dialog sentence `key` of prompts/dialog.yaml with its fields filled in."""
    return prompts.sentence("dialog", key, **fields)


# Words that describe a candidate rather than name it (the attribute clarifier reads them).
ATTRIBUTE_WORDS = frozenset(COLOUR_WORDS) | frozenset(RELATION_WORDS) | frozenset(ORDINALS) \
    | MIDDLE_WORDS | FILLERS | FILLER_AFTER_COLOUR


def split_words(text: str) -> list[str]:
    """Lower-case words without punctuation: "No, the green one!" -> [no, the, green, one]."""
    return re.sub(r"[^\w\s'-]", " ", text.lower()).split()


def match_answer(text: str) -> tuple[str | None, str]:
    """Is a confirmation answer yes or no? Returns ("yes"|"no"|None, the rest of the answer).

    The longest listed phrase that starts the answer wins, so "not that one" is a no and
    "no, the green one" is a no followed by a clarification ("the green one")."""
    words = split_words(text)
    table = prompts.load("dialog")
    best: tuple[int, str | None] = (0, None)
    for answer, key in (("yes", "yes_words"), ("no", "no_words")):
        for phrase in table.get(key, []):
            phrase_words = split_words(str(phrase))
            n = len(phrase_words)
            if n > best[0] and words[:n] == phrase_words:
                best = (n, answer)
    return best[1], " ".join(words[best[0]:]) if best[1] else ""


def is_cancel(text: str) -> bool:
    """Is the whole answer "cancel", "never mind", ...? (Then the open request is dropped.)"""
    words = split_words(text)
    return any(words == split_words(str(p)) for p in prompts.load("dialog").get("cancel_words", []))


def is_correction(text: str) -> bool:
    """After a call: does the user say it was the wrong object ("no, the other one", "not
    that one", "the other cup", "bring me the other one")? A "no" followed by a new
    request ("no, bring me the banana") is that request, not a correction."""
    words = set(split_words(text))
    listed = {str(w) for w in prompts.load("dialog").get("correction_words", [])}
    if words & listed:
        return True
    answer, rest = match_answer(text)
    return answer == "no" and not has_action_word(words_of(rest))


def describe(entry: SeenObject) -> str:
    """How the robot names a candidate in a confirmation: its colour, if known, and label."""
    colour = entry.attributes.get("colour") or entry.attributes.get("color")
    return f"{colour} {entry.label}" if colour else entry.label


def only_attributes(text: str) -> bool:
    """Is the phrase only describing words ("right", "the left one"), naming no object?"""
    words = split_words(text)
    return bool(words) and all(w in ATTRIBUTE_WORDS for w in words)


def hint_fits(hint: str, entry: SeenObject, domain=None) -> bool:
    """Does the `#hint` the user said fit this candidate once its describing words are set
    aside? "red cup" and "green" fit a cup; "red thermos" does not. `domain`: whose
    lexicon reads the noun (None: the kitchen)."""
    rest = " ".join(w for w in split_words(hint) if w not in ATTRIBUTE_WORDS)
    lexicon = lexicon_of(domain)
    return not rest or hint_matches(rest, entry.label.strip().lower(), lexicon.resolve_hint)


def with_object(call: ApiCall, slot: int, label: str) -> ApiCall:
    """The call with its `#` argument grounded in `label`. An other argument that only
    describes ("carry right, #cup" for "the cup on the right") is no object and goes."""
    args = list(call.args)
    args[slot] = "#" + label
    if len(args) == 2 and only_attributes(args[1 - slot]):
        del args[1 - slot]
    return ApiCall(call.verb, tuple(args))


def by_position(entries: Sequence[SeenObject]) -> list[SeenObject]:
    return sorted(entries, key=lambda e: (e.bbox[0] + e.bbox[2]) / 2)


def narrowed_question(entries: Sequence[SeenObject]) -> str:
    """The question that names what is left: "Which white bowl do you mean: the left one or
    the right one?" (alike candidates by position), "Which one do you mean: the red cup or
    the green cup?" (different ones by name)."""
    table = prompts.load("dialog")
    ordered = by_position(entries)
    names = [describe(e) for e in ordered]
    if len(set(names)) == len(names):
        kind, labels = table["narrowed_kind_any"], names
    else:
        kind = names[0] if len(set(names)) == 1 else table["narrowed_kind_any"]
        labels = list(table.get("positions", {}).get(len(ordered), []))
        if len(labels) != len(ordered):
            ordinals = list(table["ordinals"])
            labels = [dialog_sentence("ordinal_position", ordinal=ordinals[i % len(ordinals)])
                      for i in range(len(ordered))]
    options = [dialog_sentence("narrowed_option", option=label) for label in labels]
    joined = ", ".join(options[:-1]) + table["narrowed_or"] + options[-1]
    return dialog_sentence("narrowed_question", kind=kind, options=joined)


def about_pointed(query: str, read: ApiCall) -> str:
    """The request without the words of its other, named argument: "put the banana in the
    white bowl" -> "put the in the white bowl", so "banana" does not rule out every bowl."""
    words = split_words(query)
    for position, arg in enumerate(read.args):
        if position == read.grounded_index or only_attributes(arg):
            continue
        for word in split_words(arg):
            if word in words and word not in ATTRIBUTE_WORDS:
                words.remove(word)
    return " ".join(words)


def bare_noun(phrase: str) -> str:
    """The phrase without its describing words ("the blue bowl" -> "bowl")."""
    return " ".join(w for w in split_words(phrase) if w not in ATTRIBUTE_WORDS)


def unsaid_argument(call: ApiCall, utterance: str, generic: str = "object") -> str | None:
    """The first argument of the call (other than the pointed `#` one and the generic
    placeholder) with a word the user did not say, or None. A call must be about what was
    said: an argument from nowhere means the input was no request the NLU understood."""
    said = set(words_of(utterance))
    for arg in call.args:
        if arg.startswith("#") or arg == generic:
            continue
        for word in words_of(arg):
            if not ({word, word + "s", word + "es", word.rstrip("s")} & said):
                return arg
    return None
