"""How a response names what the user said, when the words only describe it.

The NLU writes a describing word as the hint when no noun was said ("the green one" ->
`carry #green`); the responses of DESIGN §3 put the hint where a noun goes ("Please point
exactly to the {X}."), which would say "the green.". The dialog says "the green one"
instead: the response is decided again with the hint made a noun phrase (the sentence of
prompts/dialog.yaml `attribute_as_noun`). `predict` output is unchanged: this is wording of
the dialog only.
"""
from __future__ import annotations

from dataclasses import replace

from dialog_agent.cache import PointingCache
from dialog_agent.decision import Decision, decide
from dialog_agent.dialog.utterances import dialog_sentence, only_attributes, split_words
from dialog_agent.lexicon import lexicon_of
from dialog_agent.nlu_io import ApiCall


def attribute_as_noun(decision: Decision, cache: PointingCache, domain=None) -> Decision:
    """The decision with its response worded for a describing hint ("the green one");
    `domain`: the NLU's (None: the kitchen)."""
    read = decision.read_as
    if decision.response_key is None or read is None or read.grounded_index is None:
        return decision
    slot = read.grounded_index
    hint = read.args[slot][1:].strip()
    noun = dialog_sentence("attribute_as_noun", attribute=hint)
    if not hint or not only_attributes(hint) or split_words(hint)[-1] == split_words(noun)[-1]:
        return decision
    args = list(read.args)
    args[slot] = "#" + noun
    lexicon = lexicon_of(domain)
    worded = decide(cache.pointing, cache.labels, ApiCall(read.verb, tuple(args)), lexicon.resolve_hint,
                    domain=domain)
    if worded.response_key != decision.response_key:
        return decision
    return replace(decision, text=worded.text)
