"""DESIGN §2-3: what readers must accept, and what the target grammar rejects."""
import pytest

from dialog_agent.nlu_io import (
    ApiCall, Response, SourceFormatError, TargetGrammarError, parse_meaning, parse_source,
    parse_target,
)


@pytest.mark.parametrize(
    "text, labels",
    [
        ("yes | apple, bowl, | bring it", ("apple", "bowl")),
        ("yes |  | bring it", ()),
        ("yes | , | bring it", ()),
        ("  YES|Apple ,  Cell   Phone|bring it", ("apple", "cell phone")),
        ("yes | cup, cup | bring it", ("cup", "cup")),
    ],
)
def test_source_variants(text, labels):
    source = parse_source(text)
    assert source.pointing is True
    assert source.labels == labels
    assert source.utterance == "bring it"


def test_pipe_inside_utterance_belongs_to_it():
    assert parse_source("no | | print a | b").utterance == "print a | b"


@pytest.mark.parametrize("bad", ["", "   ", "maybe | cup | hi", "yes | cup", "yes | cup |  "])
def test_bad_sources_raise_with_message(bad):
    with pytest.raises(SourceFormatError):
        parse_source(bad)


def test_targets_parse():
    call = parse_target("pour milk, #bowl")
    assert call == ApiCall("pour", ("milk", "#bowl")) and call.grounded_index == 1
    response = parse_target("I only see a cup and bowls. Please point exactly to the apple.")
    assert isinstance(response, Response) and response.key == "only_see_list"
    assert response.slots == ("a cup and bowls", "apple")


@pytest.mark.parametrize(
    "bad",
    ["", "fly #cup", "carry", "carry #a, #b", "carry a, b, c", "carry #", "Which cup do you mean"],
)
def test_bad_targets_raise(bad):
    with pytest.raises(TargetGrammarError):
        parse_target(bad)


def test_meaning_allows_bare_hash():
    assert parse_meaning("carry #").args == ("#",)
