"""The chat's side of the store: a failed save is news for the user, not a lost reply.

The dialog manager saves after every change and would raise out of the turn when the store
cannot be written, so the robot's reply would never be shown. `SaveGuard` stands in for the
store: it passes loads through, and a save that fails (a lock, a broken file, another
writer) is kept as news (`take_news`) and the conversation is remembered as unsaved. The
next save writes the whole conversation again, so the turns in between are not lost once
the store can be written. At the end `rescue` writes what could never be saved to a JSON
file beside the store file (in the temp folder for a database server), so quitting never
hides unsaved turns; a rescue file is complete or absent (`write_complete`).
"""
from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from dialog_agent.dialog.state import ConversationState
from dialog_agent.dialog.store import ConversationStore, StoreError

RESCUE_STEM = "conversations"  # rescue files of a store without a file: conversations.unsaved-ID.json


@dataclass
class SaveNews:
    """What happened to saving since the last look: a failure, or conversations that are
    complete in the store again after earlier failures."""

    failure: StoreError | None = None
    recovered: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class Rescue:
    """Where an unsaved conversation went at the end: `path`, or the `error` that stopped
    even that."""

    cid: str
    unsaved_turns: int
    reason: str
    path: Path | None = None
    error: str | None = None


class SaveGuard:
    """A ConversationStore as the manager sees it (`load`, `save`), which never raises
    from `save`."""

    def __init__(self, store: ConversationStore) -> None:
        self.store = store
        self.path = store.path  # where the store is, as the chat names it
        # The store's file, beside which rescue files go; None for a database server.
        self.file = store.path if isinstance(store.path, Path) else None
        self._news = SaveNews()
        self._unsaved: dict[str, ConversationState] = {}
        self._reasons: dict[str, StoreError] = {}
        self._saved_turns: dict[str, int] = {}  # cid -> turns in the store

    def load(self, conversation_id: str) -> ConversationState | None:
        conversation = self.store.load(conversation_id)
        if conversation is not None:
            self._saved_turns[conversation_id] = len(conversation.turns)
        return conversation

    def save(self, conversation: ConversationState) -> None:
        cid = conversation.id
        try:
            self.store.save(conversation)
        except StoreError as error:
            self._unsaved[cid] = conversation
            self._reasons[cid] = error
            self._news.failure = error
            return
        self._saved_turns[cid] = len(conversation.turns)
        if self._unsaved.pop(cid, None) is not None:
            self._reasons.pop(cid, None)
            self._news.recovered.append(cid)

    def take_news(self) -> SaveNews:
        news, self._news = self._news, SaveNews()
        return news

    def unsaved_turns(self, conversation_id: str) -> int:
        """Turns of this conversation that are in memory only (0 when it is saved)."""
        conversation = self._unsaved.get(conversation_id)
        if conversation is None:
            return 0
        return len(conversation.turns) - self._saved_turns.get(conversation_id, 0)

    @property
    def unsaved(self) -> list[str]:
        return list(self._unsaved)

    def retry(self) -> None:
        """Try once more to save every unsaved conversation (at the end of the chat)."""
        for conversation in list(self._unsaved.values()):
            self.save(conversation)

    def rescue(self) -> list[Rescue]:
        """Write every conversation that is still unsaved to a JSON file (beside the store,
        else in the temp folder): the same data `dialog-agent conversations export` gives."""
        rescued = []
        for cid, conversation in self._unsaved.items():
            reason = str(self._reasons.get(cid, "not saved"))
            text = json.dumps(conversation.to_dict(), indent=2, ensure_ascii=False) + "\n"
            stem = self.file.name if self.file is not None else RESCUE_STEM
            name = f"{stem}.unsaved-{_safe_name(cid)}.json"
            folders = [Path(tempfile.gettempdir())]
            if self.file is not None:
                folders.insert(0, self.file.parent)
            error = None
            for folder in folders:
                target = folder / name
                try:
                    write_complete(target, text)
                    rescued.append(Rescue(cid, self.unsaved_turns(cid), reason, path=target))
                    break
                except OSError as failed:
                    error = str(failed)
            else:
                rescued.append(Rescue(cid, self.unsaved_turns(cid), reason, error=error))
        return rescued


def write_complete(target: Path, text: str) -> None:
    """Write `text` to `target` so that it is complete or absent: a temporary file in the
    same folder, flushed to disk, then renamed (a full disk leaves no truncated file)."""
    temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    try:
        with open(temporary, "wb") as handle:
            handle.write(text.encode("utf-8"))
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, target)
    except BaseException:
        try:
            temporary.unlink()
        except OSError:
            pass
        raise


def _safe_name(cid: str) -> str:
    kept = "".join(c if c.isascii() and (c.isalnum() or c in "-_.") else "_" for c in cid)
    return kept[:60] or "conversation"
