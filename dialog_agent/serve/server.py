"""Run an app on uvicorn: bind first (a taken port is a one-line error), say where it
listens, and stop cleanly on SIGINT/SIGTERM.

uvicorn's own shutdown is the graceful one: it stops accepting, lets the requests in flight
finish (each turn is saved before its answer is sent) and closes WebSockets, within
`grace_s` seconds.
"""
from __future__ import annotations

import contextlib
import socket
from typing import Any, Callable, Iterator

GRACE_S = 10.0


class BindError(OSError):
    """The address cannot be listened on (taken, not ours, not an address)."""


def bind(host: str, port: int) -> socket.socket:
    """A listening socket on host:port (port 0: a free one); BindError in one line."""
    try:
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        # IPPROTO_TCP said explicitly: asyncio turns Nagle off (TCP_NODELAY) only on sockets
        # whose proto says TCP; with proto 0 each answer waits ~40 ms for a delayed ACK.
        sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
        sock.listen(128)
    except (OSError, OverflowError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise BindError(f"cannot listen on {host}:{port} ({reason})") from None
    sock.set_inheritable(True)
    return sock


def serve(app: Any, sock: socket.socket, *, access_log: bool = False,
          grace_s: float = GRACE_S, on_stop: Callable[[], None] | None = None) -> None:
    """Serve `app` on `sock` until SIGINT/SIGTERM, then run `on_stop` (close the store)."""
    import uvicorn

    class _Server(uvicorn.Server):
        """uvicorn re-raises the signal after its graceful shutdown, which would kill the
        process before the store is closed; the shutdown itself is what we want."""

        @contextlib.contextmanager
        def capture_signals(self) -> Iterator[None]:
            with super().capture_signals():
                try:
                    yield
                finally:
                    self._captured_signals.clear()

    config = uvicorn.Config(app, log_level="warning", access_log=access_log,
                            timeout_graceful_shutdown=grace_s, lifespan="off")
    server = _Server(config)
    try:
        server.run(sockets=[sock])
    finally:
        if on_stop is not None:
            on_stop()


def address(sock: socket.socket) -> str:
    host, port = sock.getsockname()[:2]
    return f"http://[{host}]:{port}" if ":" in host else f"http://{host}:{port}"
