"""The decision of DESIGN §3: candidates + object hint -> API call or clarification.

One function, `decide`, used by the dataset generator (to write targets) and by the runtime
(to turn the model's meaning into the exact sentence). Keeping it in code, not in the
network, means the wording is always exact and the model only has to understand the user.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Callable, Sequence

import prompts
from dialog_agent.labels import counted_list, pluralize, singular_forms, with_article
from dialog_agent.lexicon import lexicon_of
from dialog_agent.nlu_io import ApiCall, parse_meaning, parse_target
from dialog_agent.spelling import corrected

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

HintResolver = Callable[[str], "str | None"]


def _identity_resolver(hint: str) -> str | None:
    return hint


@dataclass(frozen=True)
class Decision:
    """The outcome: either an API call (`call`, `response_key` None) or a response.

    `text` is the final target string (DESIGN §3). `call` is that API call as a structure,
    so nobody parses `text` back. `grounded` is the index into the candidate list of the
    object the `#` argument names (None when the call has no `#`): the dialog manager hands
    that candidate's box to the robot.
    """

    text: str
    response_key: str | None = None
    grounded: int | None = None
    # The meaning as the decision read it: the `#` where it was taken to be (a misplaced `#`
    # moved, a named argument grounded), with the user's words as arguments.
    read_as: ApiCall | None = None
    call: ApiCall | None = None

    @property
    def is_api_call(self) -> bool:
        return self.response_key is None


def hint_matches(hint: str, label: str, resolve: HintResolver = _identity_resolver) -> bool:
    """Does the user's hint noun name this candidate label? ("prong" names "fork".)"""
    hint = hint.strip().lower()
    if hint == label or pluralize(label) == hint:
        return True
    resolved = resolve(hint)
    return resolved is not None and resolved == label


def clarify(
    candidates: Sequence[str], hint: str | None, resolve: HintResolver = _identity_resolver
) -> tuple[str | None, dict[str, str], int | None]:
    """Rows of the DESIGN §3 table for a pointed slot.

    Returns (response key or None, template fields, grounded candidate index). A None key
    means the slot is unambiguous and grounded in candidate `index`.
    """
    n = len(candidates)
    if hint:
        matches = [i for i, label in enumerate(candidates) if hint_matches(hint, label, resolve)]
        if n == 0:
            return "cannot_see_hint", {"X": hint}, None
        if len(matches) == 1:
            return None, {}, matches[0]
        if len(matches) > 1:
            named = [candidates[i] for i in matches]
            single = _singular_hint(hint, named, resolve)
            return "multiple_hint", {"X": single, "X_plural": pluralize(single)}, None
        if n == 1:
            return "cannot_see_hint_but_one", {"X": hint, "a_A": with_article(candidates[0])}, None
        return "only_see_list", {"X": hint, "list": counted_list(candidates)}, None
    if n == 0:
        return "cannot_see_anything", {}, None
    if n == 1:
        return None, {}, 0
    if len(Counter(candidates)) == 1:
        return "which_one_class", {"A": candidates[0]}, None
    return "point_or_describe", {}, None


def _singular_hint(hint: str, labels: Sequence[str], resolve: HintResolver) -> str:
    """The hint in the singular when the user said a plural ("those cups" -> "cup"), so
    the question says "multiple cups" and "Which cup", never "cupses"."""
    for single in singular_forms(hint):
        if any(hint_matches(single, label, resolve) for label in labels):
            return single
    return hint


def decide(
    pointing: bool,
    candidates: Sequence[str],
    meaning: ApiCall | str,
    resolve: HintResolver = _identity_resolver,
    *,
    ungrounded_generic: str = "object",
    domain: "Domain | None" = None,
) -> Decision:
    """Render a meaning (`carry #`, `carry #apple`, `pour milk, #bowl`, `open fridge`) into the
    final target for these candidates.

    - p = no: always an API call without `#` (a bare `#` becomes `ungrounded_generic`).
    - p = yes and a `#` slot: the table of DESIGN §3 decides between `#label` and a response.
    - p = yes, no `#` slot, and exactly one argument names exactly one candidate ("wash the
      cup" while pointing at a cup): that argument is grounded.
    - otherwise, no `#` slot: the API call as it is.
    A hint that is only a generic word or a category ("#fruit") counts as no hint. A `#hint`
    that names no candidate while the other argument names one or more ("pour #coffee, cup"
    while pointing at a cup) is read as pointing at that other argument: the user named the
    object they point at, the model only misplaced the `#`.

    A typing slip in a noun is read as the noun meant ("open the frigde" is `open fridge`,
    `spelling.corrected`); `read_as` keeps the words as typed, since they are what was said.

    The rendered text is checked by the target grammar before it is returned: whatever the
    candidates hold, `decide` never hands on a string that is not an API call or one of the
    responses (TargetGrammarError instead).

    `domain` (default: the kitchen) gives the API verbs, the generic words, the nouns a slip
    is read as and the wording of the responses; `resolve` is still the caller's (the
    domain's lexicon, `domain.lexicon.resolve_hint`, in the runtime).
    """
    verbs = domain.verbs if domain is not None else None
    typed = parse_meaning(meaning, verbs) if isinstance(meaning, str) else meaning
    call = ApiCall(typed.verb, tuple(corrected(arg, domain) for arg in typed.args))
    decision = _decide(pointing, candidates, call, resolve, ungrounded_generic=ungrounded_generic, domain=domain)
    if call != typed and decision.read_as is not None:
        decision = replace(decision, read_as=_as_typed(decision.read_as, call, typed))
    parse_target(decision.text, verbs, domain.response_templates() if domain is not None else None)
    return decision


def _as_typed(read: ApiCall, fixed: ApiCall, typed: ApiCall) -> ApiCall:
    """`read` with the corrected words put back as they were typed."""
    undo = {}
    for fixed_arg, typed_arg in zip(fixed.args, typed.args):
        for fixed_word, typed_word in zip(fixed_arg.lstrip("#").split(), typed_arg.lstrip("#").split()):
            undo[fixed_word] = typed_word
    args = tuple(("#" if arg.startswith("#") else "") + " ".join(undo.get(w, w) for w in arg.lstrip("#").split())
                 for arg in read.args)
    return ApiCall(read.verb, args)


def _decide(
    pointing: bool,
    candidates: Sequence[str],
    meaning: ApiCall | str,
    resolve: HintResolver,
    *,
    ungrounded_generic: str,
    domain: "Domain | None",
) -> Decision:
    call = parse_meaning(meaning, domain.verbs if domain else None) if isinstance(meaning, str) else meaning
    labels = [label.strip().lower() for label in candidates]
    slot = call.grounded_index
    if slot is None:
        if pointing:
            return _ground_named_argument(call, labels, resolve)
        return Decision(text=call.format(), read_as=call, call=call)
    hint = call.args[slot][1:].strip() or None
    lexicon = lexicon_of(domain)
    if hint is not None and lexicon.is_generic_reference(hint):
        hint = None
    if not pointing:
        args = list(call.args)
        args[slot] = hint or ungrounded_generic
        final = ApiCall(call.verb, tuple(args))
        return Decision(text=final.format(), read_as=call, call=final)
    key, fields, index = clarify(labels, hint, resolve)
    if key in ("cannot_see_hint_but_one", "only_see_list") and len(call.args) == 2:
        other = 1 - slot
        if any(hint_matches(call.args[other], label, resolve) for label in labels):
            args = list(call.args)
            args[slot], args[other] = hint, "#" + call.args[other]
            return _decide(pointing, labels, ApiCall(call.verb, tuple(args)), resolve,
                           ungrounded_generic=ungrounded_generic, domain=domain)
    if key is not None:
        text = domain.sentence(key, **fields) if domain is not None else prompts.sentence("responses", key, **fields)
        return Decision(text=text, response_key=key, read_as=call)
    args = list(call.args)
    args[slot] = "#" + labels[index]
    final = ApiCall(call.verb, tuple(args))
    return Decision(text=final.format(), grounded=index, read_as=call, call=final)


def _ground_named_argument(call: ApiCall, labels: list[str], resolve: HintResolver) -> Decision:
    """A call without `#` while pointing: ground the one argument that names exactly one
    candidate; anything less clear stays an ungrounded call."""
    named = [
        (position, matches)
        for position, arg in enumerate(call.args)
        if (matches := [i for i, label in enumerate(labels) if hint_matches(arg, label, resolve)])
    ]
    if len(named) != 1 or len(named[0][1]) != 1:
        return Decision(text=call.format(), read_as=call, call=call)
    position, (index,) = named[0]
    args = list(call.args)
    args[position] = "#" + labels[index]
    read = list(call.args)
    read[position] = "#" + read[position]
    final = ApiCall(call.verb, tuple(args))
    return Decision(text=final.format(), grounded=index, read_as=ApiCall(call.verb, tuple(read)),
                    call=final)
