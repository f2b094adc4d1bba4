"""What `dialog-agent chat --debug` shows after a turn (as `rasa shell --debug` does): the
NLU source line, the meaning, the ranked beam hypotheses with their scores and verdicts,
how one was chosen, the clarifier's cache before and after, and the state transition.

Everything is read from the structures the manager already keeps: the events the turn
logged (`EventKind.NLU_RAN` carries the prediction's ranked hypotheses, see
`dialog.context.prediction_details`) and the conversation state before and after, never
from the rendered reply.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Sequence

from rich.text import Text

import prompts
from dialog_agent.cache import SeenObject
from dialog_agent.chat.safe_text import clean
from dialog_agent.dialog.state import ConversationState, EventKind


def _say(key: str, **fields: Any) -> str:
    return prompts.sentence("chat_debug", key, **{k: str(v) for k, v in fields.items()})


@dataclass(frozen=True)
class TurnMark:
    """The conversation just before a turn: where its log stood, its state and cache."""

    events: int
    state: str
    cache: tuple[int, ...]
    pointing: bool


def mark(conv: ConversationState) -> TurnMark:
    """Remember the conversation before a turn, so `debug_view` can show what changed."""
    return TurnMark(len(conv.events), conv.state.value,
                    tuple(entry.id for entry in conv.cache.entries), conv.cache.pointing)


def name_ids(ids: Iterable[Any], objects: Sequence[SeenObject], pointing: bool = True) -> str:
    """`#3 cup, #4 cup` for object ids (ids the scene does not hold as `#9`)."""
    if not pointing:
        return _say("no_gesture")
    labels = {str(entry.id): entry.label for entry in objects}
    named = [f"#{i} {labels[str(i)]}" if str(i) in labels else f"#{i}" for i in ids]
    return clean(", ".join(named)) if named else _say("cache_empty")


def debug_view(before: TurnMark, conv: ConversationState, objects: Sequence[SeenObject],
               max_rounds: int) -> Text:
    """The debug lines of the turn that followed `before`."""
    lines = [_say("header")]
    for event in conv.events[before.events:]:
        lines.extend(_event_lines(event.kind, event.data, objects))
    after = tuple(entry.id for entry in conv.cache.entries)
    if (after, conv.cache.pointing) == (before.cache, before.pointing):
        lines.append(_say("cache_same", before=name_ids(after, objects, conv.cache.pointing)))
    else:
        lines.append(_say("cache", before=name_ids(before.cache, objects, before.pointing),
                          after=name_ids(after, objects, conv.cache.pointing)))
    rounds = _say("rounds", rounds=conv.rounds, max_rounds=max_rounds) if conv.rounds else ""
    lines.append(_say("state", before=before.state, after=conv.state.value, rounds=rounds))
    return Text("\n".join(lines), style="dim")


def _event_lines(kind: str, data: dict[str, Any], objects: Sequence[SeenObject]) -> list[str]:
    """The debug lines of one logged event (kinds with nothing to show give none)."""
    if kind in (EventKind.NLU_RAN, EventKind.MALFORMED_NLU):
        return _nlu_lines(kind, data)
    if kind == EventKind.CLARIFIER_KEPT:
        scores = ", ".join(f"#{k} {float(v):.2f}" for k, v in (data.get("scores") or {}).items())
        return [_say("clarifier", clarifier=clean(data.get("clarifier", "")),
                     text=clean(data.get("text", "")),
                     before=name_ids(data.get("candidates", ()), objects),
                     after=name_ids(data.get("kept", ()), objects)),
                _say("clarifier_scores", scores=scores or "-")]
    if kind == EventKind.OUT_OF_SCOPE:
        return [_say("out_of_scope", scope=clean(data.get("scope", "")))]
    if kind == EventKind.PERCEPTION:
        what = name_ids(data.get("ids", ()), objects, bool(data.get("pointing")))
        return [_say("perception", at=f"{float(data.get('at', 0.0)):.1f}", what=what)]
    return []


def _nlu_lines(kind: str, data: dict[str, Any]) -> list[str]:
    if kind == EventKind.MALFORMED_NLU:  # the NLU_RAN event before it said the rest
        return [_say("nlu_malformed", error=clean(data.get("error", "")))]
    lines = [_say("nlu_source", source=clean(data.get("source", "")))]
    if data.get("meaning"):
        lines.append(_say("nlu_meaning", meaning=clean(data["meaning"])))
    lines.append(_say("nlu_output", output=clean(data.get("output", "")) or "-"))
    hypotheses = data.get("hypotheses") or []
    choice = data.get("choice")
    chosen = int(data.get("rank", 0)) if choice != "none_parses" else None
    if hypotheses:
        lines.append(_say("hypotheses"))
    for hypothesis in hypotheses:
        lines.append(_hypothesis_line(hypothesis, chosen))
    if choice:
        lines.append(_say(f"choice_{choice}", rank=chosen if chosen is not None else "-"))
    return lines


def _hypothesis_line(hypothesis: dict[str, Any], chosen: int | None) -> str:
    score = hypothesis.get("score")
    rank = int(hypothesis.get("rank", 0))
    verdict = _say(f"verdict_{hypothesis.get('verdict', 'unchecked')}",
                   detail=clean(hypothesis.get("detail", "")))
    return _say("hypothesis", mark=_say("chosen_mark") if rank == chosen else " ", rank=rank,
                score=f"{float(score):8.3f}" if score is not None else f"{_say('no_score'):>8}",
                text=clean(hypothesis.get("text", "")), verdict=verdict)
