"""What the pointer decoder may write for one utterance, and how its ids become a meaning.

An argument is a span of the utterance's WordPiece pieces: it starts at a word of the
utterance and continues with the next piece or ends at a word end, `#` at most once, at most
two arguments, never the same span twice (`SpanRule`). `meaning_tokens` is the inverse of
`render`, used to build training targets.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from dialog_agent.nlu.casing import as_written
from dialog_agent.nlu.minilm.pointer_config import COMMA, END, HASH, SPECIAL, START
from dialog_agent.nlu_io import ApiCall


@dataclass(frozen=True)
class PieceView:
    """The utterance pieces of one encoded row: char spans into the lower-cased utterance."""

    text: str  # the lower-cased utterance
    spans: list[tuple[int, int]]  # per row position; (-1, -1) outside the utterance
    word_starts: list[bool]
    original: str = ""  # the utterance as written (for the capitals of names); "" = `text`

    def is_piece(self, j: int) -> bool:
        return 0 <= j < len(self.spans) and self.spans[j][0] >= 0

    def ends_word(self, j: int) -> bool:
        return not self.is_piece(j + 1) or self.word_starts[j + 1]

    def starts(self) -> list[int]:
        """Positions where an argument may start: a word start with a letter or digit."""
        return [j for j, (s, e) in enumerate(self.spans)
                if s >= 0 and self.word_starts[j] and any(ch.isalnum() for ch in self.text[s:e])]

    def span_text(self, first: int, last: int) -> str:
        return self.text[self.spans[first][0] : self.spans[last][1]]

    def written(self, first: int, last: int) -> str:
        """The span as the user wrote it: a name keeps its capitals (`casing.as_written`)."""
        start = self.spans[first][0]
        return as_written(self.span_text(first, last), self.original, start) if self.original else \
            self.span_text(first, last)


def meaning_tokens(call: ApiCall, view: PieceView, verbs: dict[str, int], fixed: int) -> list[int] | None:
    """[START, verb, ..., END] for a meaning, or None when an argument is no span of pieces."""
    tokens = [START, verbs[call.verb]] if call.verb in verbs else None
    if tokens is None:
        return None
    begins = {s: j for j, (s, e) in enumerate(view.spans) if s >= 0}
    ends = {e: j for j, (s, e) in enumerate(view.spans) if s >= 0}
    for n, arg in enumerate(call.args):
        if n:
            tokens.append(COMMA)
        if arg.startswith("#"):
            tokens.append(HASH)
            arg = arg[1:]
        if not arg:
            continue
        arg = arg.lower()  # the user's capitals ("Maria") are restored from the text, not learned
        at = view.text.find(arg)
        while at >= 0 and not (at in begins and at + len(arg) in ends):
            at = view.text.find(arg, at + 1)
        if at < 0:
            return None
        tokens.extend(fixed + j for j in range(begins[at], ends[at + len(arg)] + 1))
    tokens.append(END)
    return tokens


def render(tokens: Sequence[int], view: PieceView, verbs: list[str], fixed: int) -> str:
    """Output ids (after START) -> a meaning string like `pour milk, #bowl` ("" if no verb)."""
    if not tokens or not SPECIAL <= tokens[0] < fixed:
        return ""
    args: list[str] = []
    current: list[int] = []
    hashed = False

    def close() -> None:
        text = view.written(current[0], current[-1]) if current else ""
        args.append(("#" if hashed else "") + text)

    for token in tokens[1:]:
        if token == END:
            break
        if token == HASH:
            hashed = True
        elif token == COMMA:
            close()
            current, hashed = [], False
        elif token >= fixed:
            current.append(token - fixed)
    if current or hashed:
        close()
    return f"{verbs[tokens[0] - SPECIAL]} {', '.join(args)}".strip()


class SpanRule:
    """Allowed next output ids for one utterance, given what was written (see module doc)."""

    def __init__(self, view: PieceView, fixed: int, verb_count: int) -> None:
        self.view = view
        self.fixed = fixed
        self.verbs = list(range(SPECIAL, SPECIAL + verb_count))
        self.starts = [fixed + j for j in view.starts()]

    def allowed(self, written: list[int]) -> list[int]:
        if not written:
            return self.verbs
        args_done, hash_used, current, current_hash, first = 0, False, [], False, None
        for token in written[1:]:
            if token == HASH:
                hash_used = current_hash = True
            elif token == COMMA:
                first = (current_hash, tuple(current))
                args_done, current, current_hash = args_done + 1, [], False
            else:
                current.append(token - self.fixed)
        ids: list[int] = []
        if not current and not current_hash:  # an argument starts
            ids.extend(self.starts)
            if not hash_used:
                ids.append(HASH)
            return ids
        can_end = not current  # a bare '#'
        if current:
            last = current[-1]
            if self.view.is_piece(last + 1):
                ids.append(self.fixed + last + 1)
            can_end = self.view.ends_word(last)
            if first is not None and first[1] and self.view.span_text(first[1][0], first[1][-1]) == \
                    self.view.span_text(current[0], last):
                can_end = False  # "carry stove, stove": never an intended call
        else:
            ids.extend(self.starts)
        if can_end:
            ids.append(END)
            if args_done == 0:
                ids.append(COMMA)
        return ids
