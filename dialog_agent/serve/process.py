"""A server in a child process, for the bench and the tests: start, wait until it says
where it listens, stop (SIGTERM, then SIGKILL after a grace period) or kill at once."""
from __future__ import annotations

import os
import re
import signal
import subprocess
import threading
import time
from typing import Sequence

_LISTENING = re.compile(r"listening on (http://\S+)")


class ServerProcess:
    """`with ServerProcess(command) as server: server.url`: the process always ends."""

    def __init__(self, command: Sequence[str], *, env: dict[str, str] | None = None,
                 ready_timeout_s: float = 180.0) -> None:
        self.command = list(command)
        self.env = env
        self.ready_timeout_s = ready_timeout_s
        self.url = ""
        self.output: list[str] = []
        self._process: subprocess.Popen[str] | None = None
        self._reader: threading.Thread | None = None

    def start(self) -> "ServerProcess":
        self._process = subprocess.Popen(
            self.command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            env={**os.environ, **(self.env or {})})
        found = threading.Event()
        self._reader = threading.Thread(target=self._read, args=(found,), daemon=True)
        self._reader.start()
        deadline = time.monotonic() + self.ready_timeout_s
        while not found.wait(0.05):
            if self._process.poll() is not None or time.monotonic() > deadline:
                self.kill()
                tail = " | ".join(self.output[-5:]) or "no output"
                raise RuntimeError(f"the server did not start ({tail})")
        return self

    def _read(self, found: threading.Event) -> None:
        assert self._process is not None and self._process.stdout is not None
        for line in self._process.stdout:
            self.output.append(line.rstrip("\n"))
            match = _LISTENING.search(line)
            if match and not self.url:
                self.url = match.group(1)
                found.set()

    @property
    def pid(self) -> int:
        assert self._process is not None
        return self._process.pid

    def stop(self, grace_s: float = 30.0) -> int | None:
        """SIGTERM (graceful), then SIGKILL; the exit code."""
        if self._process is None:
            return None
        if self._process.poll() is None:
            self._process.send_signal(signal.SIGTERM)
            try:
                self._process.wait(grace_s)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        self._drain()
        return self._process.returncode

    def kill(self) -> None:
        """SIGKILL now: nothing is finished or flushed."""
        if self._process is not None and self._process.poll() is None:
            self._process.kill()
            self._process.wait()
        self._drain()

    def _drain(self) -> None:
        """Let the reader take the last lines the process wrote (`output` is then whole)."""
        if self._reader is not None:
            self._reader.join(5)

    def __enter__(self) -> "ServerProcess":
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.kill()
