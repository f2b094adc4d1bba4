"""The FastAPI app: the endpoints of docs/serve.md over a `ConversationService`.

`create_app(make_manager, store, settings)` is all a server, a test or a bench needs: the
manager factory carries the NLU (micro-batched), clarifier, clock and dialog settings; the
store is anything with the SQLite store's public methods. Endpoints are plain `def`s, so
FastAPI runs each in a worker thread and many conversations are served at once.
"""
from __future__ import annotations

import asyncio
import re
from functools import partial
from typing import Annotated, Any

from fastapi import FastAPI, HTTPException, Path, Request, Response, WebSocket
from fastapi.middleware.cors import CORSMiddleware
from starlette.concurrency import run_in_threadpool

from dialog_agent import __version__
from dialog_agent.serve import errors
from dialog_agent.serve.conversations import ConversationService, ManagerFactory, Store
from dialog_agent.serve.events import EventHub
from dialog_agent.serve.listening import SharedRecognizer, default_recognizer
from dialog_agent.serve.replies import public, rasa_out, reply_out
from dialog_agent.serve.schemas import (
    ConversationList,
    ConversationOut,
    ConversationSummary,
    CreatedOut,
    ErrorOut,
    HealthOut,
    HeardOut,
    MessageIn,
    NewConversation,
    PerceptionIn,
    PerceptionOut,
    RasaMessageIn,
    RasaReply,
    ReplyOut,
    VersionOut,
)
from dialog_agent.serve.security import BodyLimitMiddleware, TokenMiddleware
from dialog_agent.serve.settings import AUDIO_TYPES, CONVERSATION_ID_PATTERN, ServeSettings
from dialog_agent.speech.gate import acted_on
from dialog_agent.dialog.transcript import transcript

Cid = Annotated[str, Path(pattern=CONVERSATION_ID_PATTERN, description="conversation id")]
_ERRORS: dict[int | str, dict[str, Any]] = {
    code: {"model": ErrorOut} for code in (401, 404, 409, 413, 422, 500)}
_WAV_BODY = {"requestBody": {"required": True, "content": {
    "audio/wav": {"schema": {"type": "string", "format": "binary"}}}}}
NOT_CAUGHT = "not_caught"  # the reply kind of a recording in which nothing was heard
NOT_SURE = "not_sure"  # ... in which words were heard, but not surely enough to act on


def create_app(make_manager: ManagerFactory, store: Store,
               settings: ServeSettings | None = None,
               recognizer: SharedRecognizer | None = None) -> FastAPI:
    """The service app. `store` stays the caller's to close. `recognizer` hears the
    recordings sent to `/conversations/{id}/audio` (default: pocketsphinx with the language
    model of the served domain, `settings.domain`, loaded on the first recording)."""
    settings = settings or ServeSettings()
    hub = EventHub()
    service = ConversationService(make_manager, store, settings, hub)
    app = FastAPI(title="dialog-agent", version=__version__, responses=_ERRORS,
                  description="Task-oriented multimodal robot dialog (docs/serve.md).")
    app.state.service = service
    errors.install(app)
    _routes(app, service)
    _audio_route(app, service, recognizer or SharedRecognizer(
        partial(default_recognizer, settings.domain, settings.min_confidence)))
    _websocket(app, service)
    if settings.cors_origins:
        app.add_middleware(CORSMiddleware, allow_origins=list(settings.cors_origins),
                           allow_methods=["GET", "POST", "DELETE"],
                           allow_headers=["Authorization", "Content-Type"])
    app.add_middleware(BodyLimitMiddleware, limit=settings.max_body_bytes,
                       audio_limit=settings.max_audio_bytes)
    if settings.token:
        app.add_middleware(TokenMiddleware, token=settings.token)
    return app


def _routes(app: FastAPI, service: ConversationService) -> None:
    settings = service.settings

    @app.post("/conversations", status_code=201, response_model=CreatedOut)
    def create(body: NewConversation | None = None) -> CreatedOut:
        body = body or NewConversation()
        cid, state = service.create(body.id, body.scene)
        return CreatedOut(id=cid, scene=body.scene, state=state)

    @app.get("/conversations", response_model=ConversationList)
    def list_conversations() -> ConversationList:
        return ConversationList(conversations=[
            ConversationSummary(id=item.id, state=item.state, original_query=item.original_query,
                                updated_at=item.updated_at, turns=item.turns)
            for item in service.list()])

    @app.get("/conversations/{cid}", response_model=ConversationOut)
    def show(cid: Cid) -> ConversationOut:
        conv, scene = service.show(cid)
        data = conv.to_dict()
        return ConversationOut(id=conv.id, state=data["state"],
                               original_query=data["original_query"], scene=scene,
                               cache=public(data["cache"]), turns=public(data["turns"]),
                               transcript=transcript(conv))

    @app.delete("/conversations/{cid}", status_code=204)
    def delete(cid: Cid) -> Response:
        service.delete(cid)
        return Response(status_code=204)

    @app.post("/conversations/{cid}/perception", response_model=PerceptionOut)
    def perceive(cid: Cid, body: PerceptionIn) -> PerceptionOut:
        objects = [o.model_dump() for o in body.objects] if body.objects is not None else None
        result = service.perceive(cid, body.pointing, objects, body.pointed)
        return PerceptionOut(state=result.state, note=result.note,
                             reply=reply_out(result.turn) if result.turn else None)

    @app.post("/conversations/{cid}/messages", response_model=ReplyOut)
    def say(cid: Cid, body: MessageIn) -> ReplyOut:
        return reply_out(service.say(cid, body.text))

    @app.post("/webhooks/rest/webhook", response_model=list[RasaReply])
    def rasa_webhook(body: RasaMessageIn) -> list[RasaReply]:
        return rasa_out(body.sender, service.say_creating(body.sender, body.message))

    @app.get("/health", response_model=HealthOut)
    def health() -> HealthOut:
        return HealthOut(status="ok", conversations_open=len(service.locks))

    @app.get("/version", response_model=VersionOut)
    def version() -> VersionOut:
        return VersionOut(version=__version__, model=settings.model_name,
                          store=settings.store_name)


def _audio_route(app: FastAPI, service: ConversationService,
                 recognizer: SharedRecognizer) -> None:
    def hear_and_answer(cid: str, wav: bytes) -> HeardOut:
        conv, _ = service.show(cid)  # 404 before any decoding; the labels in view
        labels = [*conv.gesture.labels, *conv.cache.labels]
        hearing = recognizer.hear(wav, labels, service.settings.max_audio_seconds,
                                  answering=conv.state.awaiting)
        heard, confidence = hearing.text, round(hearing.confidence, 3)
        if not acted_on(heard, hearing.unsure):  # never an empty or unsure request to the NLU
            import prompts

            kind = NOT_SURE if heard else NOT_CAUGHT
            return HeardOut(kind=kind, text=prompts.sentence("speech", "unsure" if heard else "not_caught"),
                            state=conv.state.value, heard=heard, confidence=confidence)
        return HeardOut(**reply_out(service.say(cid, heard)).model_dump(), heard=heard,
                        confidence=confidence)

    @app.post("/conversations/{cid}/audio", response_model=HeardOut, openapi_extra=_WAV_BODY,
              responses={415: {"model": ErrorOut}, 503: {"model": ErrorOut}})
    async def say_audio(cid: Cid, request: Request) -> HeardOut:
        """One utterance as a WAV recording (any rate, channels, PCM or float): heard, then
        answered like a typed message."""
        kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
        if kind not in AUDIO_TYPES:
            raise HTTPException(415, f"Content-Type: expected audio/wav, got {kind[:60] or 'none'}")
        wav = await request.body()
        return await run_in_threadpool(hear_and_answer, cid, wav)


def _websocket(app: FastAPI, service: ConversationService) -> None:
    valid = re.compile(CONVERSATION_ID_PATTERN)

    @app.websocket("/conversations/{cid}/events")
    async def events(websocket: WebSocket, cid: str) -> None:
        """Every event of the conversation, in order, one JSON message each."""
        if not valid.match(cid) or not await run_in_threadpool(service.store.__contains__, cid):
            await websocket.close(code=4404, reason=f"no conversation {cid[:64]!r}")
            return
        subscription = service.hub.subscribe(cid)  # before accept: nothing said after the
        await websocket.accept()                     # client's handshake can be missed
        reader = asyncio.ensure_future(_until_disconnect(websocket))
        try:
            while True:
                getter = asyncio.ensure_future(subscription.queue.get())
                done, _ = await asyncio.wait({getter, reader},
                                             return_when=asyncio.FIRST_COMPLETED)
                if reader in done:
                    getter.cancel()
                    return
                message = getter.result()
                if message is None:  # deleted, or this reader fell too far behind
                    reason = ("too many unread events" if subscription.overflowed
                              else "conversation deleted")
                    await websocket.close(code=1008 if subscription.overflowed else 1000,
                                          reason=reason)
                    return
                await websocket.send_json(message)
        finally:
            reader.cancel()
            service.hub.unsubscribe(cid, subscription)


async def _until_disconnect(websocket: WebSocket) -> None:
    while True:
        message = await websocket.receive()
        if message["type"] == "websocket.disconnect":
            return
