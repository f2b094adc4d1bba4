"""What keeps the service safe to run: the bearer token, the body size limit, the bind check.

Both checks are plain ASGI middleware, so they cover every route, the WebSocket and the
OpenAPI pages alike, and answer before any body is parsed. The token is compared with
`hmac.compare_digest` (constant time). A server bound to anything but loopback without a
token is refused at start (`check_bind`): a robot's dialog must not be open to its network.
"""
from __future__ import annotations

import hmac
import json
from typing import Any, Awaitable, Callable

from dialog_agent.serve.settings import LOOPBACK_HOSTS, TOKEN_ENV

Scope = dict[str, Any]
Receive = Callable[[], Awaitable[dict[str, Any]]]
Send = Callable[[dict[str, Any]], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


class BindRefused(ValueError):
    """The server would listen on a non-loopback address without a token."""


def check_bind(host: str, token: str | None) -> None:
    """Raise BindRefused (one line) for a non-loopback `host` without a token."""
    if host not in LOOPBACK_HOSTS and not host.startswith("127.") and not token:
        raise BindRefused(
            f"--host {host}: refusing to listen beyond this machine without a token; "
            f"give --token T (or set {TOKEN_ENV}) or use --host 127.0.0.1")


def check_token(token: str) -> None:
    """A token a header can carry: printable ASCII, no spaces, at least 8 characters."""
    if len(token) < 8 or not token.isascii() or not token.isprintable() or " " in token:
        raise ValueError("--token: expected at least 8 printable ASCII characters without "
                         "spaces")


async def _answer(send: Send, status: int, message: str, extra: list | None = None) -> None:
    body = json.dumps({"error": message, "error_id": None}).encode()
    headers = [(b"content-type", b"application/json"),
               (b"content-length", str(len(body)).encode()), *(extra or [])]
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": body})


class TokenMiddleware:
    """401 for a request (or WebSocket handshake) without `Authorization: Bearer <token>`."""

    def __init__(self, app: ASGIApp, token: str) -> None:
        self.app = app
        self._expected = f"Bearer {token}".encode()

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            return await self.app(scope, receive, send)
        given = dict(scope.get("headers") or ()).get(b"authorization", b"")
        if hmac.compare_digest(given, self._expected):
            return await self.app(scope, receive, send)
        message = ("missing Authorization header: expected 'Bearer <token>'" if not given
                   else "wrong token in the Authorization header")
        if scope["type"] == "websocket":
            await receive()  # the connect message
            await send({"type": "websocket.close", "code": 1008, "reason": message})
            return
        await _answer(send, 401, message, [(b"www-authenticate", b"Bearer")])


AUDIO_PATH_SUFFIX = "/audio"  # the one route whose body is a recording, not JSON


class BodyLimitMiddleware:
    """413 for a body over `limit` bytes (`audio_limit` for a recording sent to an
    `.../audio` route), by its Content-Length or as it streams in."""

    def __init__(self, app: ASGIApp, limit: int, audio_limit: int | None = None) -> None:
        self.app = app
        self.limit = limit
        self.audio_limit = limit if audio_limit is None else audio_limit

    def limit_for(self, path: str) -> int:
        return self.audio_limit if path.endswith(AUDIO_PATH_SUFFIX) else self.limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        limit = self.limit_for(str(scope.get("path", "")))
        too_big = f"request body over {limit} bytes"
        length = dict(scope.get("headers") or ()).get(b"content-length")
        if length is not None:
            try:
                declared = int(length)
            except ValueError:
                return await _answer(send, 400, "Content-Length is not a number")
            if declared > limit:
                return await _answer(send, 413, too_big)
        # Read the (small) body here, so an oversized one is refused before any parsing.
        chunks, seen = [], 0
        while True:
            message = await receive()
            if message["type"] != "http.request":  # the client went away
                return
            chunk = message.get("body", b"")
            seen += len(chunk)
            if seen > limit:
                return await _answer(send, 413, too_big)
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        replayed = False

        async def replay() -> dict[str, Any]:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": b"".join(chunks), "more_body": False}
            return await receive()

        await self.app(scope, replay, send)
