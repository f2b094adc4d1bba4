"""`DialogClient`: the Python side of `dialog-agent serve` (docs/serve.md), for a robot.

    with DialogClient("http://127.0.0.1:5005") as client:
        cid = client.start(scene="kitchen_table")
        client.perceive(cid, pointed=[3, 4])
        reply = client.say(cid, "bring me that")       # {"kind": "question", ...}
        reply = client.say_audio(cid, wav_bytes)        # the same, spoken: + {"heard": ...}
        for event in client.events(cid):                # WebSocket: every event, in order
            ...

Every method returns the service's JSON as plain data; an error answer raises
`DialogClientError` with the status and the service's one-line message.
"""
from __future__ import annotations

import json
from typing import Any, Iterator

import httpx


class DialogClientError(RuntimeError):
    """An error answer of the service (or no answer): `status` (0: not reached), message."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(f"{status}: {message}" if status else message)
        self.status = status
        self.message = message


class DialogClient:
    """A client of one server; thread-safe as httpx.Client is (one per thread is simplest)."""

    def __init__(self, base_url: str, *, token: str | None = None, timeout_s: float = 30.0) -> None:
        self.base_url = base_url.rstrip("/")
        self._headers = {"Authorization": f"Bearer {token}"} if token else {}
        self._http = httpx.Client(base_url=self.base_url, headers=self._headers,
                                  timeout=timeout_s)
        self.timeout_s = timeout_s

    # ----------------------------------------------------------------- the robot loop

    def start(self, scene: str | None = None, conversation_id: str | None = None) -> str:
        """Open a conversation (a demo scene for trying it out); its id."""
        body = {k: v for k, v in (("scene", scene), ("id", conversation_id)) if v is not None}
        return str(self._call("POST", "/conversations", body)["id"])

    def perceive(self, conversation_id: str, objects: list[dict[str, Any]] | None = None, *,
                 pointing: bool | None = None, pointed: list[int] | None = None) -> dict[str, Any]:
        """What the robot points at now: `objects` [{"id", "label", "box", "score"}], or the
        demo scene's `pointed` ids. The answer's `reply` is set when it answered a question."""
        body: dict[str, Any] = {}
        if objects is not None:
            body["objects"] = objects
        if pointed is not None:
            body["pointed"] = pointed
        if pointing is not None:
            body["pointing"] = pointing
        return self._call("POST", f"/conversations/{conversation_id}/perception", body)

    def say(self, conversation_id: str, text: str) -> dict[str, Any]:
        """One utterance; the reply {"kind", "text", "state", "call"}."""
        return self._call("POST", f"/conversations/{conversation_id}/messages", {"text": text})

    def say_audio(self, conversation_id: str, wav_bytes: bytes) -> dict[str, Any]:
        """One utterance as a WAV recording; the reply to what was heard, with `heard` (the
        words; "" and `kind` "not_caught" when nothing was heard) and `confidence` (`kind`
        "not_sure", nothing acted on, when it is below the server's --min-confidence)."""
        return self._call("POST", f"/conversations/{conversation_id}/audio",
                          content=wav_bytes, headers={"Content-Type": "audio/wav"})

    def events(self, conversation_id: str) -> "EventStream":
        """The conversation's events from now on (WebSocket), connected before this returns,
        so nothing said afterwards is missed. Iterate it (blocks); it ends when the
        conversation is deleted or the stream is closed."""
        url = "ws" + self.base_url[4:] + f"/conversations/{conversation_id}/events"
        return EventStream(url, self._headers, self.timeout_s)

    # ----------------------------------------------------------------- the rest

    def conversation(self, conversation_id: str) -> dict[str, Any]:
        return self._call("GET", f"/conversations/{conversation_id}")

    def conversations(self) -> list[dict[str, Any]]:
        return list(self._call("GET", "/conversations")["conversations"])

    def delete(self, conversation_id: str) -> None:
        self._call("DELETE", f"/conversations/{conversation_id}")

    def health(self) -> dict[str, Any]:
        return self._call("GET", "/health")

    def _call(self, method: str, path: str, body: Any = None, *, content: bytes | None = None,
              headers: dict[str, str] | None = None) -> Any:
        try:
            if content is not None:
                response = self._http.request(method, path, content=content, headers=headers)
            else:
                response = self._http.request(method, path, json=body)
        except httpx.HTTPError as error:
            raise DialogClientError(0, f"{self.base_url}{path}: {error}") from None
        if response.status_code >= 400:
            try:
                message = str(response.json().get("error"))
            except (ValueError, AttributeError):
                message = response.text[:200]
            raise DialogClientError(response.status_code, message)
        return response.json() if response.content else None

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> "DialogClient":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class EventStream:
    """An open WebSocket of one conversation's events; iterate for dicts, `close()` to stop."""

    def __init__(self, url: str, headers: dict[str, str], timeout_s: float) -> None:
        from websockets.exceptions import InvalidStatus, WebSocketException
        from websockets.sync.client import connect

        self.url = url
        try:
            self._socket = connect(url, additional_headers=headers, open_timeout=timeout_s)
        except InvalidStatus as error:
            raise DialogClientError(error.response.status_code, f"{url}: events refused") from None
        except (OSError, WebSocketException, TimeoutError) as error:
            raise DialogClientError(0, f"{url}: {error}") from None

    def __iter__(self) -> Iterator[dict[str, Any]]:
        from websockets.exceptions import ConnectionClosed

        try:
            for message in self._socket:
                yield json.loads(message)
        except ConnectionClosed as error:
            if error.rcvd is not None and error.rcvd.code not in (1000, 1001):
                raise DialogClientError(0, f"events closed: {error.rcvd.reason or error.rcvd.code}") from None

    def close(self) -> None:
        self._socket.close()

    def __enter__(self) -> "EventStream":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
