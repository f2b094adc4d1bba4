"""DESIGN §3: one test per row of the response table, plus lists, plurals and articles."""
import pytest

from dialog_agent.decision import decide
from dialog_agent.labels import counted_list, pluralize, with_article


def fork_lexicon(hint: str):
    return {"prong": "fork", "mug": "cup"}.get(hint)


def test_no_candidates_with_hint():
    d = decide(True, [], "carry #apple")
    assert d.text == "I cannot see the apple. Please point exactly to it."
    assert d.response_key == "cannot_see_hint"


def test_no_candidates_without_hint():
    d = decide(True, [], "carry #")
    assert d.text == "I cannot see anything. Please point exactly to the object you refer to."


def test_one_candidate_other_than_hint_uses_article():
    assert decide(True, ["apple"], "take #cup").text == (
        "I cannot see the cup, but I see an apple. Please point exactly to the cup."
    )
    assert decide(True, ["cup"], "take #apple").text == (
        "I cannot see the apple, but I see a cup. Please point exactly to the apple."
    )


def test_several_candidates_hint_not_among_them_lists_counted():
    d = decide(True, ["frisbee", "cup", "wine glass", "wine glass"], "take #apple")
    assert d.text == "I only see a frisbee, a cup, and wine glasses. Please point exactly to the apple."


def test_hint_seen_more_than_once():
    d = decide(True, ["cup", "bowl", "cup"], "wash #cup")
    assert d.text == "I see multiple cups. Which cup do you mean?"


def test_all_one_class_without_hint():
    assert decide(True, ["knife", "knife"], "take #").text == "Which knife do you mean?"


def test_several_classes_without_hint():
    d = decide(True, ["cup", "bowl"], "carry #")
    assert d.text == "Please point exactly to the object you refer to or describe it."


def test_single_fitting_candidate_is_grounded():
    d = decide(True, ["apple"], "carry #")
    assert (d.text, d.grounded, d.is_api_call) == ("carry #apple", 0, True)


def test_hint_naming_one_of_several_is_grounded_with_coco_label():
    d = decide(True, ["spoon", "fork", "bowl"], "take #prong", fork_lexicon)
    assert (d.text, d.grounded) == ("take #fork", 1)


def test_pointed_object_in_second_slot():
    assert decide(True, ["bowl"], "pour milk, #").text == "pour milk, #bowl"
    assert decide(True, ["apple", "bowl"], "insert #apple, bowl").text == "insert #apple, bowl"


def test_no_pointing_is_always_an_api_call_without_hash():
    assert decide(False, ["cup", "cup"], "carry #apple").text == "carry apple"
    assert decide(False, [], "open fridge").text == "open fridge"


def test_invalid_meaning_raises():
    from dialog_agent.nlu_io import TargetGrammarError

    with pytest.raises(TargetGrammarError):
        decide(True, ["cup"], "fly #cup")


@pytest.mark.parametrize(
    "labels, expected",
    [
        (["cup", "bowl"], "a cup and a bowl"),
        (["cell phone", "cell phone"], "cell phones"),
        (["scissors", "umbrella"], "scissors and an umbrella"),
        (["frisbee", "cup", "wine glass", "wine glass"], "a frisbee, a cup, and wine glasses"),
        (["knife", "knife", "person", "person"], "knives and people"),
    ],
)
def test_counted_list(labels, expected):
    assert counted_list(labels) == expected


def test_articles_and_plurals():
    assert with_article("orange") == "an orange"
    assert with_article("hot dog") == "a hot dog"
    assert pluralize("sandwich") == "sandwiches"
    assert pluralize("bottle of water") == "bottles of water"
    assert pluralize("strawberry") == "strawberries"


def test_category_word_as_hint_counts_as_generic_reference():
    assert decide(True, ["orange"], "carry #fruit").text == "carry #orange"
    assert decide(True, ["apple", "banana"], "carry #that fruit").text == (
        "Please point exactly to the object you refer to or describe it."
    )
    assert decide(True, ["cup", "cup"], "take #thing").text == "Which cup do you mean?"


def test_named_candidate_without_hash_is_grounded_while_pointing():
    d = decide(True, ["cup"], "wash cup")
    assert (d.text, d.grounded) == ("wash #cup", 0)
    assert decide(True, ["wine glass"], "insert glass, cupboard", fork_lexicon).text == (
        "insert glass, cupboard"  # fork_lexicon does not know "glass"
    )
    # nothing named, or two candidates of that class: the call stays as it is
    assert decide(True, ["cup"], "open fridge").text == "open fridge"
    assert decide(True, ["cup", "cup"], "wash cup").text == "wash cup"
    assert decide(False, ["cup"], "wash cup").text == "wash cup"


def test_a_phrase_naming_a_class_is_not_generic():
    from dialog_agent.lexicon import is_generic_reference

    assert is_generic_reference("that fruit") and is_generic_reference("thing")
    assert not is_generic_reference("soft toy")  # names a teddy bear
    assert decide(True, ["book"], "carry #soft toy").text.startswith("I cannot see the soft toy")


def test_misplaced_hash_moves_to_the_argument_that_names_the_pointed_object():
    d = decide(True, ["cup"], "pour #coffee, cup")
    assert (d.text, d.grounded) == ("pour coffee, #cup", 0)
    # the hinted object is really missing: the clarification stays
    assert decide(True, ["cup"], "pour #coffee, bowl").response_key == "cannot_see_hint_but_one"
    # the hint names a candidate twice: ask which one, never move
    assert decide(True, ["cup", "cup"], "insert #cup, cup").response_key == "multiple_hint"


def test_misplaced_hash_on_an_object_seen_twice_asks_which():
    d = decide(True, ["bowl", "bowl"], "insert #apple, bowl")
    assert d.text == "I see multiple bowls. Which bowl do you mean?"


def test_decide_never_renders_an_ungrammatical_target():
    from dialog_agent.nlu_io import TargetGrammarError

    with pytest.raises(TargetGrammarError):
        decide(True, ["cup'; drop table"], "carry #")
    with pytest.raises(TargetGrammarError):
        decide(True, ["#cup"], "carry #")
