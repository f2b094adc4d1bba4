"""The operations behind the endpoints: create, perceive, say, show, list, delete.

Why each request builds a fresh manager from the store: the store is the one truth that
several servers share. Under the conversation's lock, a request loads the conversation,
runs the turn on the real `DialogManager`, and the manager saves it; if another server
changed the conversation meanwhile, the store's version check refuses the save (nothing of
this turn was written) and the turn is run again on the fresh copy. So two servers never
interleave or overwrite one conversation's turns, and a turn that was answered is saved.
Only after the save are the turn's events published to WebSocket subscribers.
"""
from __future__ import annotations

import dataclasses
import uuid
from dataclasses import dataclass
from typing import Any, Callable, Protocol, TypeVar

from dialog_agent.cache import SeenObject
from dialog_agent.dialog.manager import DialogManager
from dialog_agent.perception.base import PerceptionProvider, PointingUpdate
from dialog_agent.serve.events import EventHub
from dialog_agent.serve.locks import ConversationLocks
from dialog_agent.serve.replies import public
from dialog_agent.serve.scenes import ConversationView, demo_scene
from dialog_agent.serve.settings import ServeSettings
from dialog_agent.dialog.state import ConversationState, Event, Turn
from dialog_agent.dialog.store import CONFLICT, StoreError

SCENE_EVENT = "scene"  # the event that records a conversation's demo scene (data: name)

ManagerFactory = Callable[[PerceptionProvider | None], DialogManager]
T = TypeVar("T")


class Store(Protocol):
    """What the service needs of a store: the SQLite store's public methods."""

    def save(self, conversation: ConversationState) -> None: ...
    def load(self, conversation_id: str) -> ConversationState | None: ...
    def delete(self, conversation_id: str) -> bool: ...
    def list(self) -> list[Any]: ...
    def __contains__(self, conversation_id: object) -> bool: ...
    def close(self) -> None: ...


class NotFound(KeyError):
    """No such conversation (404)."""

    def __str__(self) -> str:
        return str(self.args[0])


class Exists(ValueError):
    """The id is taken (409)."""


class BadField(ValueError):
    """A request that is well-formed but does not fit this conversation (422), by field."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field


@dataclass(frozen=True)
class PerceptionResult:
    state: str
    turn: Turn | None
    note: str | None


@dataclass
class _Session:
    """One request's manager, the conversation it loaded, and where its log stood."""

    manager: DialogManager
    conv: ConversationState
    scene: str | None
    events_before: int
    state_before: str


def scene_of(conv: ConversationState) -> str | None:
    for event in conv.events:
        if event.kind == SCENE_EVENT:
            return str(event.data.get("name"))
    return None


def event_messages(conv: ConversationState, start: int, state_before: str) -> list[dict[str, Any]]:
    """The log events from `start` on as WebSocket messages, each API call also as its own
    `api_call` message and a change of state as a `state` message."""
    messages: list[dict[str, Any]] = []
    for seq in range(start, len(conv.events)):
        event = conv.events[seq]
        messages.append({"conversation": conv.id, "seq": seq, **public(event.to_dict())})
        turn = event.data.get("turn") if event.kind == "system_said" else None
        if turn and turn.get("kind") == "api_call":
            messages.append({"conversation": conv.id, "seq": seq, "kind": "api_call",
                             "at": event.at, "data": public(turn)})
    if conv.state.value != state_before:
        messages.append({"conversation": conv.id, "seq": len(conv.events) - 1, "kind": "state",
                         "at": conv.events[-1].at if conv.events else 0.0,
                         "data": {"from": state_before, "to": conv.state.value}})
    return messages


class _RequestStore:
    """The store as one request's manager sees it. `start()` saves the conversation it has
    just loaded, unchanged; while `quiet`, that write (one fsync per turn) is skipped."""

    def __init__(self, store: Store, *, quiet: bool) -> None:
        self.store = store
        self.quiet = quiet

    def load(self, conversation_id: str) -> ConversationState | None:
        return self.store.load(conversation_id)

    def save(self, conversation: ConversationState) -> None:
        if not self.quiet:
            self.store.save(conversation)


class ConversationService:
    """The service's conversations over one store and one manager factory."""

    def __init__(self, make_manager: ManagerFactory, store: Store,
                 settings: ServeSettings, hub: EventHub) -> None:
        self.make_manager = make_manager
        self.store = store
        self.settings = settings
        self.hub = hub
        self.locks = ConversationLocks()

    # ----------------------------------------------------------------- operations

    def create(self, cid: str | None, scene: str | None) -> tuple[str, str]:
        """A new conversation (demo scene pointing applied); (id, state)."""
        if scene is not None:
            try:
                demo_scene(scene, self.settings.domain)
            except ValueError as error:
                raise BadField("scene", str(error)) from None
        cid = cid or uuid.uuid4().hex[:12]
        with self.locks.hold(cid, self.settings.lock_timeout_s):
            if cid in self.store:
                raise Exists(f"conversation {cid!r} already exists")
            try:
                session = self._open(cid, scene=scene, new=True)
            except StoreError as error:
                if error.kind == CONFLICT:
                    raise Exists(f"conversation {cid!r} already exists") from None
                raise
            self._publish(session)
            return cid, session.conv.state.value

    def perceive(self, cid: str, pointing: bool | None, objects: list[dict[str, Any]] | None,
                 pointed: list[int] | None) -> PerceptionResult:
        def step(session: _Session) -> PerceptionResult:
            update = self._update(session, pointing, objects, pointed)
            turn = session.manager.perceive(cid, update)
            note = session.manager.gesture_note(cid)
            return PerceptionResult(session.conv.state.value, turn, note)

        if objects is not None and pointed is not None:
            raise BadField("pointed", "give either objects or pointed, not both")
        return self._locked(cid, step)

    def say(self, cid: str, text: str) -> Turn:
        return self._locked(cid, lambda session: session.manager.say(cid, text))

    def say_creating(self, cid: str, text: str) -> Turn:
        """`say`, opening the conversation first when it is new (Rasa's sender ids)."""
        try:
            return self.say(cid, text)
        except NotFound:
            try:
                self.create(cid, None)
            except Exists:
                pass  # created meanwhile by another request
            return self.say(cid, text)

    def show(self, cid: str) -> tuple[ConversationState, str | None]:
        session = self._locked(cid, lambda session: session)
        return session.conv, session.scene

    def list(self) -> list[Any]:
        return self.store.list()

    def delete(self, cid: str) -> None:
        with self.locks.hold(cid, self.settings.lock_timeout_s):
            if not self.store.delete(cid):
                raise NotFound(f"no conversation {cid!r}")
        self.hub.close(cid)

    # ----------------------------------------------------------------- sessions

    def _locked(self, cid: str, step: Callable[[_Session], T]) -> T:
        """Run `step` on a freshly loaded copy under the lock; again on a newer copy when
        another writer saved this conversation in between."""
        with self.locks.hold(cid, self.settings.lock_timeout_s):
            for attempt in range(self.settings.conflict_retries + 1):
                if cid not in self.store:
                    raise NotFound(f"no conversation {cid!r}")
                try:
                    session = self._open(cid)
                    result = step(session)
                except StoreError as error:
                    if error.kind == CONFLICT and attempt < self.settings.conflict_retries:
                        continue
                    raise
                self._publish(session)
                return result
        raise AssertionError("unreachable")

    def _open(self, cid: str, *, scene: str | None = None, new: bool = False) -> _Session:
        """A manager with the conversation loaded (`new`: created, with its demo scene's
        pointing applied), and where its log stood before this request."""
        view = ConversationView(self.settings.domain)
        manager = self.make_manager(view)
        request_store = _RequestStore(manager.store, quiet=not new)
        manager.store = request_store
        manager.start(cid)
        request_store.quiet = False
        conv = view.conversation = manager.state(cid)
        if not new:
            view.scene = scene_of(conv)
            return _Session(manager, conv, view.scene, len(conv.events), conv.state.value)
        view.scene = scene
        session = _Session(manager, conv, scene, 0, conv.state.value)
        if scene is not None:
            conv.events.append(Event(at=manager.clock(), kind=SCENE_EVENT, data={"name": scene}))
            found = demo_scene(scene, self.settings.domain)
            at = manager.clock()
            manager.perceive(cid, PointingUpdate(
                at, found.pointing, tuple(self._seen(found.candidates(found.pointed), at))))
        return session

    def _update(self, session: _Session, pointing: bool | None,
                objects: list[dict[str, Any]] | None, pointed: list[int] | None) -> PointingUpdate:
        at = session.manager.clock()
        if pointed is not None:
            if session.scene is None:
                raise BadField("pointed", "this conversation has no demo scene; send the "
                               "objects the robot points at as objects")
            try:
                candidates = demo_scene(session.scene).candidates(pointed)
            except ValueError as error:
                raise BadField("pointed", str(error)) from None
        else:
            candidates = tuple(
                SeenObject(id=o["id"], label=o["label"], bbox=tuple(o["box"]),  # type: ignore[arg-type]
                           score=o["score"], attributes=dict(o["attributes"]))
                for o in objects or ())
        candidates = self._seen(candidates, at)
        return PointingUpdate(at, bool(candidates) if pointing is None else pointing,
                              tuple(candidates))

    @staticmethod
    def _seen(entries: Any, at: float) -> list[SeenObject]:
        return [dataclasses.replace(entry, last_seen=at) for entry in entries]

    def _publish(self, session: _Session) -> None:
        messages = event_messages(session.conv, session.events_before, session.state_before)
        if messages:
            self.hub.publish(session.conv.id, messages)
