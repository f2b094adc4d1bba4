"""What the dialog manager needs of a conversation store, as a Protocol (like the NLU, the
clarifier and the perception provider): the SQLite `ConversationStore` is one; a second
store (PostgreSQL, say) fits by having the same methods, without touching the manager."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from dialog_agent.dialog.state import ConversationState

if TYPE_CHECKING:  # the record `list()` returns; the SQLite module defines it
    from dialog_agent.dialog.store import StoredConversation


@runtime_checkable
class Store(Protocol):
    """Saves, loads, lists and exports conversations; raises `StoreError` with one line."""

    def save(self, conversation: ConversationState) -> None:
        """Write the conversation at once (CONFLICT when another writer changed it)."""
        ...

    def delete(self, conversation_id: str) -> bool:
        """Remove one conversation; False when it was not stored."""
        ...

    def load(self, conversation_id: str) -> ConversationState | None:
        """The stored conversation, or None when the id is not stored."""
        ...

    def __contains__(self, conversation_id: object) -> bool: ...

    def list(self) -> list["StoredConversation"]:
        """All stored conversations, the most recently changed first."""
        ...

    def check_integrity(self) -> None:
        """StoreError (BROKEN) when the store's pages are damaged (before an export)."""
        ...

    def export_json(self, conversation_id: str | None = None) -> dict[str, Any]:
        """One conversation as `to_dict()`, or all under {"conversations": [...]}."""
        ...

    def write_json(self, out_path: str | Path, conversation_id: str | None = None) -> Path:
        """`export_json` written to a file."""
        ...

    def close(self) -> None: ...

    def __enter__(self) -> "Store": ...

    def __exit__(self, *exc: object) -> None: ...
