"""Which argument of a call is the pointed one, when the words only point ("that", "this
thing", "it"), and whether that needs a gesture the robot does not see.

The NLU marks a pointing reference with `#` ("bring me that" -> `carry #`). It sometimes
writes the pointing word itself as the argument ("clean this thing" -> `wash thing`); such
an argument names nothing, so it is read as the pointed slot too. Without a gesture
(p = no) a pointed slot that names nothing cannot be acted on: `carry object` would be a
call with a meaningless argument, so the robot asks the user to point instead.
"""
from __future__ import annotations

from dialog_agent.cache import PointingCache
from dialog_agent.decision import Decision, decide
from dialog_agent.lexicon import lexicon_of
from dialog_agent.nlu_io import ApiCall


def generic_as_pointed(decision: Decision, cache: PointingCache, domain=None) -> Decision:
    """A call without `#` whose one generic argument ("thing", "it") names nothing is
    decided again with that argument as the pointed slot (`wash thing` -> `wash #`);
    `domain`: the NLU's (None: the kitchen)."""
    lexicon = lexicon_of(domain)
    read = decision.read_as
    if not decision.is_api_call or read is None or read.grounded_index is not None:
        return decision
    generic = [i for i, arg in enumerate(read.args) if lexicon.is_generic_reference(arg)]
    if len(generic) != 1:
        return decision
    args = list(read.args)
    args[generic[0]] = "#"
    return decide(cache.pointing, cache.labels, ApiCall(read.verb, tuple(args)), lexicon.resolve_hint,
                  domain=domain)


def needs_gesture(decision: Decision, cache: PointingCache, domain=None) -> bool:
    """No gesture, and the call's pointed slot names nothing ("bring me that", "toss
    this"): only a gesture can say which object is meant."""
    read = decision.read_as
    if cache.pointing or not decision.is_api_call or read is None:
        return False
    slot = read.grounded_index
    if slot is None:
        return False
    hint = read.args[slot][1:].strip()
    lexicon = lexicon_of(domain)
    return not hint or lexicon.is_generic_reference(hint)
