"""Reading an utterance's parts before the NLU (DESIGN §5.4): small talk, reasons,
coordinated requests and "it"."""
import pytest

from dialog_agent.dialog.utterance_parts import (
    refer_back,
    social_kind,
    split_requests,
    without_reasons,
)


@pytest.mark.parametrize("text, kind", [
    ("thanks", "thanks"), ("Thank you very much, robot!", "thanks"), ("cheers mate", "thanks"),
    ("hello", "greeting"), ("good morning robot", "greeting"), ("hey there", "greeting"),
    ("good job", "praise"), ("well done!", "praise"), ("that was great", "praise"),
    ("bye", "farewell"),
])
def test_small_talk_is_recognised_by_its_kind(text, kind):
    assert social_kind(text) == kind


@pytest.mark.parametrize("text", ["hello, bring me that", "thanks, now wash the cup",
                                  "nice cup", "", "what a great cup"])
def test_anything_besides_small_talk_is_not(text):
    assert social_kind(text) is None


@pytest.mark.parametrize("text, asked, reason", [
    ("pass me the scissors, I need to cut some paper", "pass me the scissors",
     "I need to cut some paper"),
    ("I want to cut some paper, can you hand me the scissors?", "can you hand me the scissors?",
     "I want to cut some paper"),
    ("bring me the cup because I am thirsty", "bring me the cup", "because I am thirsty"),
    ("give me the knife so I can slice the bread", "give me the knife", "so I can slice the bread"),
    ("give me the sponge to wash the plate", "give me the sponge", "to wash the plate"),
])
def test_the_reason_is_set_aside(text, asked, reason):
    assert without_reasons(text) == (asked, [reason])


@pytest.mark.parametrize("text", ["I need to cut some paper", "bring me that",
                                  "I need you to bring me the cup", "give me something to drink",
                                  "move the cup to the left", "throw it to the bin"])
def test_a_request_without_a_reason_is_left_whole(text):
    assert without_reasons(text) == (text, [])


@pytest.mark.parametrize("text, parts", [
    ("give me the fork and the knife", ["give me the fork", "give me the knife"]),
    ("put the banana and the apple in the bowl",
     ["put the banana in the bowl", "put the apple in the bowl"]),
    ("wash that knife and then put it away", ["wash that knife", "put it away"]),
    ("wash the cup, then put it away", ["wash the cup", "put it away"]),
    ("wash and dry the cup", ["wash the cup", "dry the cup"]),
    ("give me the fork, the knife and the spoon",
     ["give me the fork", "give me the knife", "give me the spoon"]),
    ("put the cup and the bowl in the sink and then bring me the apple",
     ["put the cup in the sink", "put the bowl in the sink", "bring me the apple"]),
])
def test_coordinated_requests_are_split_in_the_order_said(text, parts):
    assert split_requests(text) == parts


@pytest.mark.parametrize("text", ["bring me that", "bring me the salt, please",
                                  "the red one and the green one", "pour the milk into that bowl",
                                  "fill the cup with water and milk"])
def test_one_request_stays_one(text):
    assert split_requests(text) == [text]


def test_it_names_the_object_of_the_part_before():
    assert refer_back("put it away", "knife") == "put the knife away"
    assert refer_back("put them in the sink", "cups") == "put the cups in the sink"
    assert refer_back("open the fridge", "knife") == "open the fridge"
