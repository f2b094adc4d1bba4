"""How the chat shows things: the scene table, the pointing, robot turns, the state.

Functions return rich renderables and never print, so the session decides where output goes
(a terminal, or a recording console in tests).
"""
from __future__ import annotations

from typing import Any, Sequence

from rich.console import Group
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

import prompts
from dialog_agent.cache import SeenObject
from dialog_agent.chat.safe_text import clean, plain

POINTED_STYLE = "bold yellow"


def _say(key: str, **fields: str) -> str:
    return prompts.sentence("chat", key, **fields)


def format_bbox(bbox: Sequence[float]) -> str:
    return "[" + ", ".join(f"{v:g}" for v in bbox) + "]"


def colour_of(entry: SeenObject) -> str:
    return str(entry.attributes.get("colour") or entry.attributes.get("color") or "-")


def describe_entry(entry: SeenObject) -> str:
    """`#4 cup (green)`: how the chat names an object in one line (printable as is)."""
    colour = colour_of(entry)
    return clean(f"#{entry.id} {entry.label}" + (f" ({colour})" if colour != "-" else ""))


def pointing_text(objects: Sequence[SeenObject], pointing: bool, ids: Sequence[int]) -> Text:
    """What the user's (simulated) hand does now."""
    if not pointing:
        return Text(_say("pointing_none"), style="dim")
    if not ids:
        return Text(_say("pointing_nothing"), style=POINTED_STYLE)
    by_id = {entry.id: entry for entry in objects}
    named = ", ".join(describe_entry(by_id[i]) if i in by_id else f"#{i}" for i in ids)
    return plain(_say("pointing_now", objects=named), POINTED_STYLE)


def scene_table(name: str, objects: Sequence[SeenObject], pointing: bool,
                pointed_ids: Sequence[int], image: str | None = None) -> Table:
    """The scene: every object with id, label, box and colour; pointed ones highlighted."""
    title = plain(f"Scene {name}" + (f"  ({image})" if image else ""))
    table = Table(title=title, title_justify="left", caption_justify="left")
    table.add_column("id", justify="right")
    table.add_column("label")
    table.add_column("box (x1, y1, x2, y2)")
    table.add_column("colour")
    table.add_column("pointed")
    order = {object_id: n for n, object_id in enumerate(pointed_ids, start=1)}
    for entry in objects:
        pointed = pointing and entry.id in order
        table.add_row(
            plain(entry.id), plain(entry.label), plain(format_bbox(entry.bbox)),
            plain(colour_of(entry)), plain(f"<- {order[entry.id]}" if pointed else ""),
            style=POINTED_STYLE if pointed else None,
        )
    table.caption = Text(pointing_text(objects, pointing, pointed_ids).plain)
    return table


def robot_says(text: str, style: str = "bold cyan") -> Text:
    line = Text(f"{_say('robot')}> ", style=style)
    line.append(clean(text), style=style.replace("bold ", ""))
    return line


def turn_view(turn: Any) -> Panel | Text | Group:
    """A dialog-manager Turn: its note first ("OK, I drop my question."), the calls that
    went out before it in the same reply, in order, then the turn itself."""
    note = getattr(turn, "note", None)
    before = tuple(getattr(turn, "before", ()))
    if not note and not before:
        return _one_turn_view(turn)
    parts: list[Any] = [robot_says(note, "bold white")] if note else []
    parts += [_one_turn_view(earlier) for earlier in before]
    return Group(*parts, _one_turn_view(turn))


def _one_turn_view(turn: Any) -> Panel | Text:
    """A question as a line; an API call as a panel with the grounded object (id, label,
    box), which is what the robot would act on."""
    if turn.kind != "api_call":
        style = {"gave_up": "bold red", "info": "bold white"}.get(turn.kind, "bold cyan")
        return robot_says(turn.text, style)
    call = turn.api_call.format() if turn.api_call is not None else turn.text
    body = Text(clean(call), style="bold green")
    grounded = turn.grounded
    if grounded is not None:
        body.append(f"\n{_say('grounded')}: ", style="white")
        body.append(f"{describe_entry(grounded)}  box {format_bbox(grounded.bbox)}",
                    style=POINTED_STYLE)
    else:
        body.append(f"\n{_say('no_grounded')}", style="dim")
    second = getattr(turn, "second", None)
    if second is not None:  # the object the other argument names ("the bowl")
        body.append(f"\n{_say('second_grounded')}: ", style="white")
        body.append(f"{describe_entry(second)}  box {format_bbox(second.bbox)}", style="white")
    return Panel(body, title=Text(_say("api_call")), title_align="left", expand=False,
                 border_style="green")


def state_view(cid: str, state: Any) -> Table:
    """The conversation state as DESIGN §5 lists it."""
    table = Table(title=plain(_say("state_title", cid=cid)), title_justify="left",
                  show_header=False)
    table.add_column("field", style="bold")
    table.add_column("value", overflow="fold")
    value = getattr(state.state, "value", state.state)
    cache = state.cache
    entries = ", ".join(describe_entry(e) for e in cache.entries) or "(empty)"
    rows = (("state", value), ("original query", state.original_query or "-"),
            ("last response", state.last_response or "-"),
            ("pointing (p)", "yes" if cache.pointing else "no"), ("cache", entries),
            ("rounds", state.rounds),
            ("still to do", "; ".join(getattr(state, "queued", ())) or "-"),
            ("events", len(state.events)))
    for field, shown in rows:
        table.add_row(Text(field), plain(shown))
    return table
