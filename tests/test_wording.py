"""Every response template against the inputs that broke its wording (issue 22, item 7): a
hint that is already plural ("those cups") and a hint that only describes ("the green
one"). No sentence may pluralise a plural ("cupses") or use a describing word as a noun
("Please point exactly to the green.")."""
import re

import pytest

import prompts
from dialog_agent.cache import PointingCache
from dialog_agent.decision import decide
from dialog_agent.dialog.hint_wording import attribute_as_noun
from dialog_agent.labels import pluralize, singular_forms
from dialog_agent.lexicon import resolve_hint
from dialog_agent.nlu_io import parse_response
from dialog_agent.perception.timeline import TimelineProvider
from dialog_fakes import entry

# Candidate labels that reach each response key of a `#hint` slot, for a hint naming `label`.
HINT_CASES = {
    "cannot_see_hint": lambda label: [],
    "multiple_hint": lambda label: [label, label],
    "cannot_see_hint_but_one": lambda label: ["bowl" if label != "bowl" else "cup"],
    "only_see_list": lambda label: ["tv", "laptop", "laptop"],
}
PLURAL_HINTS = {"cups": "cup", "bowls": "bowl", "knives": "knife", "mugs": "cup",
                "wine glasses": "wine glass", "forks": "fork"}
ATTRIBUTE_HINTS = ["green", "left", "bigger", "second"]


def test_every_response_with_a_hint_is_covered():
    with_hint = {key for key, text in prompts.load("responses").items() if "{X" in str(text)}
    assert with_hint == set(HINT_CASES)


def _double_plurals(text: str, nouns: list[str]) -> list[str]:
    words = set(re.findall(r"[a-z]+", text.lower()))
    doubled = {pluralize(pluralize(n)).split()[-1] for n in nouns}
    return sorted(w for w in words & doubled if w not in {pluralize(n).split()[-1] for n in nouns})


@pytest.mark.parametrize("key", sorted(HINT_CASES))
@pytest.mark.parametrize("hint", sorted(PLURAL_HINTS))
def test_a_plural_hint_is_never_pluralised_again(key, hint):
    label = PLURAL_HINTS[hint]
    labels = HINT_CASES[key](label)
    decision = decide(True, labels, f"carry #{hint}", resolve_hint)
    assert decision.response_key == key
    nouns = [hint, *singular_forms(hint)]
    assert _double_plurals(decision.text, nouns) == [], decision.text
    assert parse_response(decision.text) is not None


def test_the_multiple_question_asks_about_one_of_them():
    text = decide(True, ["cup", "cup"], "carry #cups", resolve_hint).text
    assert text == "I see multiple cups. Which cup do you mean?"
    text = decide(True, ["wine glass"] * 2, "carry #wine glasses", resolve_hint).text
    assert text == "I see multiple wine glasses. Which wine glass do you mean?"


def test_a_singular_hint_is_unchanged():
    assert decide(True, ["cup", "cup"], "carry #cup", resolve_hint).text == \
        "I see multiple cups. Which cup do you mean?"
    assert decide(True, ["scissors"] * 2, "carry #scissors", resolve_hint).text == \
        "I see multiple scissors. Which scissors do you mean?"


@pytest.mark.parametrize("key", ["cannot_see_hint", "cannot_see_hint_but_one", "only_see_list"])
@pytest.mark.parametrize("hint", ATTRIBUTE_HINTS)
def test_a_describing_hint_is_said_with_a_noun(key, hint):
    labels = HINT_CASES[key]("cup")
    cache = PointingCache()
    cache.update([entry(i + 1, label) for i, label in enumerate(labels)], True, 0.0)
    decision = attribute_as_noun(decide(True, labels, f"carry #{hint}", resolve_hint), cache)
    assert decision.response_key == key
    assert not re.search(rf"\bthe {hint}[.,?]", decision.text), decision.text
    assert f"the {prompts.sentence('dialog', 'attribute_as_noun', attribute=hint)}" in decision.text


def test_the_dialog_says_the_describing_hint_with_a_noun():
    from dialog_agent.clarifiers.attribute import AttributeClarifier
    from dialog_agent.dialog.manager import DialogManager
    from dialog_agent.nlu.base import MeaningNLU

    class GreenNLU(MeaningNLU):
        def meaning(self, source):
            return "carry #green"

    bowl, knife = entry(1, "bowl", "white"), entry(2, "knife", "grey", x=100)
    manager = DialogManager(GreenNLU(), AttributeClarifier(),
                            TimelineProvider((bowl, knife), [(0.0, [1, 2])]), clock=lambda: 1.0)
    cid = manager.start()
    assert manager.say(cid, "give me the green one").text == \
        "I only see a bowl and a knife. Please point exactly to the green one."
