"""An argument keeps the capitals the user wrote where they say something about the word
(a name), and only there (`dialog_agent.nlu.casing`)."""
from dialog_agent.nlu.casing import as_written
from dialog_agent.nlu_io import parse_meaning, parse_target


def test_a_name_keeps_its_capitals():
    assert as_written("maria", "give this to Maria") == "Maria"
    assert as_written("tv", "turn on the TV please") == "TV"
    assert as_written("new york", "send it to New York") == "New York"


def test_capitals_that_mark_no_word_are_dropped():
    assert as_written("milk", "Milk, please") == "milk"  # the start of the sentence
    assert as_written("maria", "thanks. Maria needs it") == "maria"
    assert as_written("milk", "BRING ME THE MILK") == "milk"  # shouted
    assert as_written("maria", "Give This To Maria") == "maria"  # Title Case
    assert as_written("maria", "give this to maria") == "maria"  # as typed


def test_a_span_not_in_the_text_is_left_as_it_is():
    assert as_written("anna", "give this to Maria") == "anna"
    assert as_written("mar", "give this to Maria") == "mar"  # no whole word


def test_the_grammar_accepts_a_name_in_capitals():
    assert parse_meaning("carry #, Maria").args == ("#", "Maria")
    assert parse_target("carry #cup, Maria").args == ("#cup", "Maria")
