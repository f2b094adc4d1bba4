"""A reply the user corrected (`dialog-agent interactive`): as a story expectation, and as
a training example in the generator's format for the next `train`.

Why here and not in the chat: the same inversion (which meaning would have produced the
right reply for this source?) serves any front end that lets a person say what the robot
should have answered. A meaning is found, never invented: it must be one the NLU's beam
wrote, or the corrected call itself, with its pointed slot written as `#` or `#hint`, and
the real `decide` must turn it into exactly the corrected reply.
"""
from __future__ import annotations

from typing import Any, Iterable, Sequence

from dialog_agent.cache import SeenObject
from dialog_agent.decision import decide
from dialog_agent.lexicon import lexicon_of
from dialog_agent.nlu.consistency import misfit
from dialog_agent.nlu_io import (
    ApiCall,
    TargetGrammarError,
    parse_meaning,
    parse_response,
    parse_source,
    parse_target,
)

ORIGIN = "interactive correction"  # the `origin` field of a corrected example


def _grammar(domain: Any) -> tuple[Any, Any]:
    """The verbs and response templates of `domain` (None, None: the kitchen's)."""
    return (domain.verbs, domain.response_templates()) if domain is not None else (None, None)


def corrected_expectations(reply: str, seen: Sequence[SeenObject], domain: Any = None) -> dict[str, Any]:
    """The expect_* keys of a story turn whose right reply is `reply`: an API call (with
    the object its `#label` names, when exactly one object `seen` has that label) or the
    exact sentence. `domain`: the NLU's (None: the kitchen)."""
    try:
        target = parse_target(reply, *_grammar(domain))
    except TargetGrammarError:
        return {"expect": reply}
    if not isinstance(target, ApiCall):
        return {"expect": reply, "expect_kind": "question"}
    found: dict[str, Any] = {"expect_call": target.format()}
    slot = target.grounded_index
    if slot is None:
        found["expect_grounded"] = "none"
    else:
        ids = [entry.id for entry in seen if entry.label == target.args[slot][1:]]
        if len(ids) == 1:
            found["expect_grounded"] = ids[0]
    return found


def _variants(meaning: str, verbs: Any = None) -> Iterable[str]:
    """The meaning, and the same with its pointed slot written as a bare `#`."""
    yield meaning
    try:
        call = parse_meaning(meaning, verbs)
    except TargetGrammarError:
        return
    slot = call.grounded_index
    if slot is not None and call.args[slot] != "#":
        args = list(call.args)
        args[slot] = "#"
        yield ApiCall(call.verb, tuple(args)).format()


def find_meaning(source: str, reply: str, beam: Sequence[str] = (), domain: Any = None) -> str | None:
    """The meaning (of `reply` if it is a call, then of the beam's hypotheses) that `decide`
    turns into exactly `reply` for this source, preferring one that fits the words; None
    when there is none. `domain`: the NLU's (None: the kitchen)."""
    parsed = parse_source(source)
    verbs = _grammar(domain)[0]
    lexicon = lexicon_of(domain)
    options = list(dict.fromkeys(v for m in (reply, *beam) for v in _variants(m, verbs)))
    deciding = []
    for option in options:
        try:
            meaning = parse_meaning(option, verbs)
        except TargetGrammarError:
            continue
        decision = decide(parsed.pointing, parsed.labels, meaning, lexicon.resolve_hint, domain=domain)
        if decision.text == reply:
            deciding.append((meaning, decision))
    if not deciding:
        return None
    said = f" {' '.join(parsed.utterance.lower().split())} "

    def rank(found: tuple[ApiCall, Any]) -> tuple[bool, bool]:
        meaning, decision = found
        slot = meaning.grounded_index
        unsaid_hint = slot is not None and f" {meaning.args[slot][1:]} " not in f"{said} "
        return misfit(decision.read_as or meaning, parsed.utterance, lexicon) is not None, \
            unsaid_hint and meaning.args[slot] != "#"

    return min(deciding, key=rank)[0].format()  # min keeps the first of equals


def training_example(source: str, reply: str, beam: Sequence[str] = (),
                     conversation: str = "", domain: Any = None) -> dict[str, Any] | None:
    """A JSONL record as `nlu_data` writes them (source, meaning, target, category,
    template, ...) teaching that `source` gets `reply`; None when no meaning gives it.
    `domain`: the NLU's (None: the kitchen)."""
    meaning = find_meaning(source, reply, beam, domain)
    if meaning is None:
        return None
    verbs, responses = _grammar(domain)
    response = parse_response(reply, responses)
    if response is not None:
        category = "clarification"
    else:
        call = parse_meaning(reply, verbs)
        category = (f"api_{'one' if len(call.args) == 1 else 'two'}_"
                    f"{'point' if '#' in reply else 'nopoint'}")
    parsed = parse_meaning(meaning, verbs)
    slot = parsed.grounded_index
    hint = parsed.args[slot][1:] or None if slot is not None else None
    return {"source": source, "meaning": meaning, "target": reply, "category": category,
            "template": response.key if response is not None else None, "narration": "",
            "verb": parsed.verb, "pointed_slot": slot, "hint": hint, "origin": ORIGIN,
            "conversation": conversation}
