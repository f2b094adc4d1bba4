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


@pytest.mark.parametrize("label, reason", [
    ("cup'; drop table turns;--", "holds ';'"),
    ("{x}", "holds '{'"),
    ("c\x00up", "U+0000"),
    ("cu\u200bp", "U+200B"),
    ("#cup", "holds '#'"),
    ("-cup", "starts with '-'"),
    ("caf\u00e9", "holds '\u00e9'"),
    ("x" * 61, "longer than 60 characters"),
])
def test_labels_an_api_call_cannot_carry_are_refused(label, reason):
    with pytest.raises(SourceFormatError, match="label") as caught:
        parse_source(f"yes | cup, {label} | bring that")
    assert reason in str(caught.value)


def test_a_leading_bom_is_ignored_and_utterance_controls_are_spaces():
    source = parse_source("\ufeffyes | cup | bring\x00the\u200b cup")
    assert source.pointing and source.labels == ("cup",)
    assert source.utterance == "bring the cup"


@pytest.mark.parametrize("line", [
    "maybe" * 100_000 + " | cup | hi",
    "yes cup " * 100_000,
    "yes | " + "x" * 100_000 + " | hi",
    "yes | cup | " + "a" * 100_000,
])
def test_error_messages_quote_at_most_about_80_characters(line):
    with pytest.raises(SourceFormatError) as caught:
        parse_source(line)
    assert len(str(caught.value)) < 300


def test_target_errors_quote_a_bounded_excerpt():
    with pytest.raises(TargetGrammarError) as caught:
        parse_target("carry " + "a;" * 50_000)
    assert len(str(caught.value)) < 300
