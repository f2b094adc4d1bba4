"""Helpers for the service tests: an app on the fake NLU, and a server process running it."""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from dialog_fakes import FakeNLU, WordClarifier

from dialog_agent.serve.app import create_app
from dialog_agent.serve.batching import BatchingNLU
from dialog_agent.serve.factory import manager_factory
from dialog_agent.serve.process import ServerProcess
from dialog_agent.serve.settings import ServeSettings
from dialog_agent.dialog.store import ConversationStore

FAKE_SERVER = Path(__file__).resolve().parent / "serve_fake_server.py"


def fake_app(store: ConversationStore, *, nlu: Any = None, clock: Any = None,
             **settings: Any):
    """The real app over the fake NLU and the word clarifier."""
    options = {"clock": clock} if clock is not None else {}
    make = manager_factory(BatchingNLU(nlu or FakeNLU()), WordClarifier(), store, **options)
    return create_app(make, store, ServeSettings(**settings))


def fake_server(store: str, *extra: str) -> ServerProcess:
    """`serve_fake_server.py` in a child process (not started yet)."""
    return ServerProcess([sys.executable, str(FAKE_SERVER), "--store", store, *extra],
                         ready_timeout_s=60)
