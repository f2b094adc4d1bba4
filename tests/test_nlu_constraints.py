"""Span-constrained decoding: every valid meaning stays reachable, copying slips do not."""

import pytest

from nlu_tiny_data import tiny_samples

from dialog_agent.nlu.t5.constraints import SpanConstraint, SpanVocabulary
from dialog_agent.nlu.model_input import normalize_source
from dialog_agent.nlu.t5.encoding import EOS_ID, Tokenizer, output_to_model_text
from dialog_agent.nlu_io import parse_source
from training.tokenizer import train_tokenizer


@pytest.fixture(scope="module")
def vocab(tmp_path_factory) -> SpanVocabulary:
    rows = tiny_samples()
    texts = [normalize_source(r["source"]) for r in rows] + [output_to_model_text(r["meaning"]) for r in rows]
    texts += ["put # washing up liquid, sink", "pour milk, # bowl", "put #, counter"] * 3
    path = train_tokenizer(texts, tmp_path_factory.mktemp("tok") / "spiece.model", 400)
    return SpanVocabulary(Tokenizer(path))


def _walk(vocab, utterance, meaning):
    """Feed the meaning's tokens one by one; return the first refused position or None."""
    constraint = SpanConstraint(vocab, utterance)
    tokens = vocab.tokenizer.encode([output_to_model_text(meaning)])[0]  # ends with eos
    written = []
    for position, token in enumerate(tokens):
        decision = constraint.allowed(written)
        if decision is not None:
            verb, ids = decision
            if not (token in ids or (verb and vocab.verb_continuation[token])):
                return position
        written.append(token)
    return None


def test_every_meaning_of_the_data_is_reachable(vocab):
    for row in tiny_samples():
        utterance = parse_source(row["source"]).utterance
        assert _walk(vocab, utterance, row["meaning"]) is None, row
    assert _walk(vocab, "Put the washing up liquid in the sink!", "put #washing up liquid, sink") is None
    assert _walk(vocab, "it's time to put the thing on the counter", "put #, counter") is None
    assert _walk(vocab, "pour some milk into this", "pour milk, #") is None
    assert _walk(vocab, "bring me that", "carry #") is None


def test_arguments_the_user_never_said_are_refused(vocab):
    assert _walk(vocab, "wash the cup", "wash knife") is not None
    assert _walk(vocab, "put the washing up liquid in the sink", "put washing washing up liquid") is not None
    assert _walk(vocab, "wash the cup", "wash cup, #, cup") is not None  # at most two arguments
    assert _walk(vocab, "take this, this", "take #, #") is not None  # at most one '#'


def test_the_same_span_twice_cannot_end_the_call(vocab):
    constraint = SpanConstraint(vocab, "carry the knife to the stove")
    tokens = vocab.tokenizer.encode([output_to_model_text("carry stove, stove")])[0][:-1]
    verb, ids = constraint.allowed(tokens)
    assert EOS_ID not in ids
    tokens = vocab.tokenizer.encode([output_to_model_text("carry knife, stove")])[0][:-1]
    assert EOS_ID in constraint.allowed(tokens)[1]


def test_only_verb_classes_can_be_written(vocab):
    assert _walk(vocab, "fetch the cup", "fetch cup") is not None
    assert _walk(vocab, "switch the oven on", "turn-on oven") is None
