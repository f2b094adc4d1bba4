"""The Store Protocol: the SQLite store fits it method for method, and any other store
with those methods (here one kept in memory) works under the manager unchanged."""
import inspect
import json
from pathlib import Path

from dialog_agent.dialog.manager import DialogManager, DialogState
from dialog_agent.dialog.state import ConversationState
from dialog_agent.dialog.store import ConversationStore
from dialog_agent.dialog.store_protocol import Store
from dialog_agent.perception.timeline import TimelineProvider
from dialog_fakes import FakeClock, FakeNLU, WordClarifier, entry

OBJECTS = (entry(1, "cup", "red", x=0), entry(2, "cup", "green", x=100))


def _methods(cls: type) -> dict[str, inspect.Signature]:
    """The public methods a class of ours defines or inherits from another class of ours."""
    own: dict = {}
    for klass in reversed(cls.__mro__):
        if klass.__module__.startswith("dialog_agent"):
            own.update(vars(klass))
    names = [n for n in own if callable(own[n])
             and (not n.startswith("_") or n in ("__contains__", "__enter__", "__exit__"))]
    return {n: inspect.signature(own[n]) for n in names}


def test_the_protocol_has_exactly_the_public_methods_of_the_sqlite_store(tmp_path):
    protocol, sqlite = _methods(Store), _methods(ConversationStore)
    assert sorted(protocol) == sorted(sqlite)
    for name, signature in protocol.items():
        assert list(signature.parameters) == list(sqlite[name].parameters), name
    assert isinstance(ConversationStore(tmp_path / "c.db"), Store)


class MemoryStore:
    """A second store: conversations kept as JSON-ready dicts in memory."""

    def __init__(self) -> None:
        self.rows: dict[str, dict] = {}

    def save(self, conversation: ConversationState) -> None:
        self.rows[conversation.id] = conversation.to_dict()

    def load(self, conversation_id: str) -> ConversationState | None:
        row = self.rows.get(conversation_id)
        return ConversationState.from_dict(row) if row is not None else None

    def delete(self, conversation_id: str) -> bool:
        return self.rows.pop(conversation_id, None) is not None

    def __contains__(self, conversation_id: object) -> bool:
        return conversation_id in self.rows

    def list(self) -> list:
        return []  # this fake keeps no StoredConversation lines

    def check_integrity(self) -> None:
        pass  # nothing on disk to be damaged

    def export_json(self, conversation_id=None) -> dict:
        if conversation_id is not None:
            return self.rows[conversation_id]
        return {"conversations": list(self.rows.values())}

    def write_json(self, out_path, conversation_id=None) -> Path:
        out = Path(out_path)
        out.write_text(json.dumps(self.export_json(conversation_id)), encoding="utf-8")
        return out

    def close(self) -> None:
        pass

    def __enter__(self) -> "MemoryStore":
        return self

    def __exit__(self, *exc: object) -> None:
        pass


def test_another_store_resumes_a_conversation_in_a_new_manager():
    store = MemoryStore()
    assert isinstance(store, Store)

    def manager() -> DialogManager:
        provider = TimelineProvider(OBJECTS, [(0.0, [1, 2])])
        return DialogManager(FakeNLU(), WordClarifier(), provider, clock=FakeClock(10.0),
                             store=store)

    first = manager()
    cid = first.start("k")
    assert first.say(cid, "bring me that cup").kind == "question"
    second = manager()
    second.start("k")
    assert second.state("k").state is DialogState.AWAITING_CLARIFICATION
    turn = second.say("k", "the green one")
    assert (turn.kind, turn.text, turn.grounded.id) == ("api_call", "carry #cup", 2)
    assert store.load("k").state is DialogState.RESOLVED
