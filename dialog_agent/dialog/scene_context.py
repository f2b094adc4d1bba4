"""The whole scene as context, not only what is pointed at (DESIGN §5.4).

Perception reports every object the robot sees (`PerceptionProvider.objects()`), pointed
at or not. Two uses of it here:

- No gesture, and a call's argument names exactly one object the robot sees ("bring me the
  banana", one banana on the table): the call acts on that object; the call string stays as
  the decision wrote it (no `#`: nothing was pointed at), the Turn grounds the object.
- A response that would say the robot cannot see the object ("I cannot see the apple")
  while the scene holds such an object outside the gesture: the robot says that it sees
  it, not where the user points, and asks to point at it.

A provider that knows only the pointed objects gives nothing here: today's behaviour stays.
"""
from __future__ import annotations

from dialog_agent.cache import PointingCache, SeenObject
from dialog_agent.decision import Decision
from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.utterances import bare_noun, hint_fits, only_attributes
from dialog_agent.labels import counted_list
from dialog_agent.nlu_io import ApiCall

# The responses that say the hint's object is not where the user points.
# ("I only see cups" says what the gesture hits, not what the robot sees: it stays.)
NOT_THERE = frozenset({"cannot_see_hint", "cannot_see_hint_but_one"})


def named_in_scene(ctx: StepContext, phrase: str, exclude: set[int]) -> list[SeenObject]:
    """The objects the robot sees (not in `exclude`) that `phrase` names, narrowed by its
    describing words ("the red cup") when it names several."""
    if not phrase or only_attributes(phrase) or ctx.domain.lexicon.is_generic_reference(phrase):
        return []
    found = [o for o in ctx.visible() if o.id not in exclude and hint_fits(phrase, o, ctx.domain)]
    if len(found) > 1 and ctx.clarifier is not None and phrase != bare_noun(phrase):
        result = ctx.clarifier.clarify(phrase, found, ctx.image_path(found))
        found = [o for o in found if o.id in set(result.kept)] or found
    return found


def seen_object(ctx: StepContext, call: ApiCall, read: ApiCall | None) -> SeenObject | None:
    """No gesture: the one object the robot sees that the call's object names (the
    pointed slot of the meaning, else the one argument that names exactly one object)."""
    slot = read.grounded_index if read is not None else None
    positions = [slot] if slot is not None else range(len(call.args))
    named = [found for p in positions
             if len(found := named_in_scene(ctx, call.args[p], set())) == 1]
    return named[0][0] if len(named) == 1 else None


def elsewhere(ctx: StepContext, decision: Decision, cache: PointingCache) -> list[SeenObject]:
    """The objects outside the gesture that the hint of a "not there" response names."""
    read = decision.read_as
    if decision.response_key not in NOT_THERE or read is None or read.grounded_index is None:
        return []
    hint = read.args[read.grounded_index][1:].strip()
    return named_in_scene(ctx, hint, {e.id for e in cache.entries})


def seen_elsewhere_text(objects: list[SeenObject], hint: str) -> tuple[str, dict[str, str]]:
    """The dialog sentence key and fields for "I see an apple, but not where you point"."""
    return "seen_elsewhere", {"seen": counted_list([o.label for o in objects]), "X": hint}
