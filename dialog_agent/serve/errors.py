"""Every error answer of the service: JSON `{"error": one line, "error_id": ...}`.

A bad request names its field (422); a missing conversation is 404, a busy or taken one
409, an unusable store 503. Anything else is logged with a fresh error id and answered 500
with that id: no traceback ever reaches a client.
"""
from __future__ import annotations

import logging
import uuid
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException

from dialog_agent.serve.conversations import BadField, Exists, NotFound
from dialog_agent.serve.listening import BadRecording, NoRecognizer
from dialog_agent.serve.locks import ConversationBusy
from dialog_agent.dialog.store import CONFLICT, LOCKED, StoreError

log = logging.getLogger("dialog_agent.serve")
_QUOTE = 60


def _field(loc: tuple[Any, ...]) -> str:
    """('body', 'objects', 0, 'box') -> objects[0].box"""
    parts = list(loc[1:] if loc and loc[0] in ("body", "path", "query") else loc)
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or str(loc[0] if loc else "body")


def validation_message(errors: list[dict[str, Any]]) -> str:
    """The first problem (an unknown field first: it usually causes the others), as
    `FIELD: message`."""
    if not errors:
        return "body: invalid request"
    detail = next((e for e in errors if e.get("type") == "extra_forbidden"), errors[0])
    kind, loc = detail.get("type"), tuple(detail.get("loc") or ())
    if kind == "json_invalid":
        return f"body: not valid JSON ({detail.get('ctx', {}).get('error', 'parse error')})"
    if kind == "extra_forbidden":
        return f"{_field(loc)}: unknown field"
    if kind == "missing":
        return ("body: missing: expected a JSON object" if loc == ("body",)
                else f"{_field(loc)}: missing (a required field)")
    message = str(detail.get("msg", "invalid value")).splitlines()[0]
    got = ""
    if "input" in detail and kind not in ("missing", "label", "unique_id"):
        text = repr(detail["input"])
        got = f", got {text if len(text) <= _QUOTE else text[:_QUOTE] + '...'}"
    return f"{_field(loc)}: {message}{got}"


def _error(status: int, message: str, error_id: str | None = None, **headers: str) -> JSONResponse:
    return JSONResponse({"error": message, "error_id": error_id}, status_code=status,
                        headers=headers or None)


def install(app: FastAPI) -> None:
    """Register the handlers on `app`."""

    @app.exception_handler(RequestValidationError)
    async def invalid(request: Request, error: RequestValidationError) -> JSONResponse:
        return _error(422, validation_message(list(error.errors())))

    @app.exception_handler(BadField)
    async def bad_field(request: Request, error: BadField) -> JSONResponse:
        return _error(422, str(error))

    @app.exception_handler(BadRecording)
    async def bad_recording(request: Request, error: BadRecording) -> JSONResponse:
        return _error(422, str(error))

    @app.exception_handler(NoRecognizer)
    async def no_recognizer(request: Request, error: NoRecognizer) -> JSONResponse:
        return _error(503, str(error))

    @app.exception_handler(NotFound)
    async def not_found(request: Request, error: NotFound) -> JSONResponse:
        return _error(404, str(error))

    @app.exception_handler(Exists)
    async def exists(request: Request, error: Exists) -> JSONResponse:
        return _error(409, str(error))

    @app.exception_handler(ConversationBusy)
    async def busy(request: Request, error: ConversationBusy) -> JSONResponse:
        return _error(409, str(error), **{"Retry-After": "1"})

    @app.exception_handler(StoreError)
    async def store_error(request: Request, error: StoreError) -> JSONResponse:
        if error.kind == CONFLICT:  # other servers kept changing it: every retry was refused
            return _error(409, "the conversation was changed by another server meanwhile; "
                          "retry", **{"Retry-After": "1"})
        error_id = uuid.uuid4().hex[:12]
        log.error("error %s: store: %s", error_id, error)
        status = 503 if error.kind == LOCKED else 500
        return _error(status, f"the conversation store cannot be used now ({error.kind})",
                      error_id)

    @app.exception_handler(HTTPException)
    async def http_error(request: Request, error: HTTPException) -> JSONResponse:
        return _error(error.status_code, str(error.detail), **(error.headers or {}))

    @app.exception_handler(Exception)
    async def internal(request: Request, error: Exception) -> JSONResponse:
        error_id = uuid.uuid4().hex[:12]
        log.error("error %s: %s %s", error_id, request.method, request.url.path,
                  exc_info=(type(error), error, error.__traceback__))
        return _error(500, f"internal error (error id {error_id})", error_id)
