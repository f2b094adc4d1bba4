"""A typing slip in a noun is read as the noun meant, and only a slip: names, English words
and plurals stay as typed (`dialog_agent.spelling`, used by `decide`)."""
from dialog_agent.decision import decide
from dialog_agent.lexicon import resolve_hint
from dialog_agent.spelling import corrected


def test_slips_in_known_nouns_are_read_as_the_noun():
    assert corrected("frigde") == "fridge"
    assert corrected("the kettel") == "the kettle"
    assert corrected("remtoe") == "remote"
    assert corrected("botle") == "bottle"


def test_words_that_are_no_slip_stay_as_typed():
    for word in ("friend", "brother", "full cup", "plates", "Maria", "peter", "mug", "cpu", "toastie"):
        assert corrected(word) == word, word


def test_the_decision_reads_a_slipped_noun_as_the_noun_meant():
    assert decide(False, [], "open frigde", resolve_hint).text == "open fridge"
    pointed = decide(True, ["refrigerator"], "open #frigde", resolve_hint)
    assert pointed.text == "open #refrigerator"
    assert pointed.read_as.args == ("#frigde",)  # what was said, for the fit checks
    assert decide(True, ["bottle"], "pour milk, #botle", resolve_hint).text == "pour milk, #bottle"
