"""What a stored row's columns must hold, checked when a row is read.

SQLite keeps whatever a column is given (its types are affinities, not rules), so a row
edited by hand or by another program may hold text in `updated_at` or `version`. Each
reader checks the columns it uses here and reports a bad row by its id, one line, instead
of a traceback; the other rows are still read.
"""
from __future__ import annotations

import math
from typing import Any

from dialog_agent.dialog.state import DialogState

_STATES = frozenset(state.value for state in DialogState)
_QUOTE = 40
MAX_VERSION = 2**62  # the next save adds one; SQLite integers end at 2**63 - 1


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= _QUOTE else text[:_QUOTE] + "..."


def version_problem(version: Any) -> str | None:
    """Why `version` is not a row version (a whole number the next save can increase), or None."""
    if isinstance(version, bool) or not isinstance(version, int) or not 0 <= version < MAX_VERSION:
        return f"version is {_shown(version)}, not a whole number from 0 to {MAX_VERSION - 1}"
    return None


def is_utf8(text: str) -> bool:
    """False when `text` holds the lone surrogates that stand for bytes that were not UTF-8."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def listed_row_problem(cid: Any, state: Any, query: Any, updated_at: Any, version: Any,
                       turns: Any) -> str | None:
    """Why a row cannot be listed (the first bad column), or None when every column fits."""
    if not isinstance(cid, str):
        return f"id is {_shown(cid)}, not text"
    for name, value in (("id", cid), ("state", state), ("original_query", query)):
        if isinstance(value, str) and not is_utf8(value):
            return f"{name} holds bytes that are not UTF-8 (a damaged row)"
    if state not in _STATES:
        return f"state is {_shown(state)}, not one of {', '.join(sorted(_STATES))}"
    if query is not None and not isinstance(query, str):
        return f"original_query is {_shown(query)}, not text"
    if (isinstance(updated_at, bool) or not isinstance(updated_at, (int, float))
            or not math.isfinite(updated_at) or updated_at < 0):
        return f"updated_at is {_shown(updated_at)}, not a time in seconds"
    problem = version_problem(version)
    if problem is not None:
        return problem
    if turns is not None and (isinstance(turns, bool) or not isinstance(turns, int) or turns < 0):
        return f"turns is {_shown(turns)}, not a count"
    return None
