"""A new request while a question is open ("chuck that apple in the bin" while the robot
waits for "which cup?") is a new request, not an answer: the question is dropped, said in
one short sentence, and the request is handled.

How a request is told from an answer: it has an action word, and the NLU reads it as a
call whose verb is another than the open request's ("wash the red cup", "bring me that"
after "chuck that apple in the bin" + "Please point exactly to the apple."), or with the
same verb and an object of its own: an argument the user said that names something ("the
apple"), not only a describing word ("the green one") or a pointing word ("that one"),
that is of another kind than the object the open request named, or none of the objects
the open question is about.
Coordinated requests ("give me the fork and the knife") are a new request too.
"""
from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from dialog_agent.cache import SeenObject
from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.scope import has_action_word, words_of
from dialog_agent.dialog.state import ConversationState, Turn
from dialog_agent.dialog.steps.request_parts import start_request
from dialog_agent.dialog.utterance_parts import split_requests, without_reasons
from dialog_agent.dialog.utterances import bare_noun, dialog_sentence, hint_fits, only_attributes
from dialog_agent.labels import pluralize
from dialog_agent.nlu_io import ApiCall, Source

if TYPE_CHECKING:
    from dialog_agent.domains import Domain


def is_new_request(ctx: StepContext, conv: ConversationState, utterance: str) -> bool:
    """While a question is open: is this utterance a request of its own?"""
    domain = ctx.domain
    if not has_action_word(words_of(utterance), domain) or conv.original_query is None:
        return False
    parts = split_requests(without_reasons(utterance, domain)[0], domain)
    if len(parts) > 1:  # several requests are no answer to one question
        return True
    first = parts[0]
    gesture = conv.gesture
    sources = [Source(gesture.pointing, tuple(gesture.labels), text).format()
               for text in (first, conv.original_query)]
    new, old = (p.meaning for p in ctx.interpret(sources))
    if new is None:
        return False
    if old is not None and old.verb != new.verb:
        return True
    objects = own_objects(new, first, domain)
    if not objects:
        return False
    named_before = own_objects(old, conv.original_query, domain) if old is not None else []
    if named_before and not any(_same_kind(a, b, domain) for a in objects for b in named_before):
        return True  # "bring me the apple" + ... + "bring me those cups"
    about = _asked_about(conv)
    return not any(hint_fits(name, entry, domain) for name in objects for entry in about)


def _same_kind(one: str, other: str, domain: "Domain") -> bool:
    """Do two object phrases name the same kind ("red cup", "cups", "mug")?"""
    a, b = bare_noun(one), bare_noun(other)
    if a == b or pluralize(a) == b or pluralize(b) == a:
        return True
    kind = domain.lexicon.resolve_hint(a)
    return kind is not None and kind == domain.lexicon.resolve_hint(b)


def own_objects(meaning: ApiCall, said: str, domain: "Domain") -> list[str]:
    """The arguments of a meaning that name an object the user said ("apple", "bin"):
    not a bare `#`, a generic word ("thing"), or only describing words ("green")."""
    words = set(words_of(said))
    found = []
    for arg in meaning.args:
        name = arg.lstrip("#").strip()
        if not name or domain.lexicon.is_generic_reference(name) or only_attributes(name):
            continue
        if set(words_of(name)) <= words:
            found.append(name)
    return found


def _asked_about(conv: ConversationState) -> list[SeenObject]:
    """The objects the open question is about."""
    if conv.second is not None:
        return list(conv.second.candidates)
    if conv.pending is not None:
        return [conv.pending.candidate, *conv.gesture.entries]
    return list(conv.gesture.entries)


def switch_request(ctx: StepContext, conv: ConversationState, utterance: str) -> Turn:
    """Drop the open question (one sentence, the reply's note) and handle the request; the
    same request said again is handled afresh without the note."""
    again = words_of(utterance) == words_of(conv.original_query or "")
    turn = start_request(ctx, conv, utterance)
    return turn if again else replace(turn, note=dialog_sentence("question_dropped"))
