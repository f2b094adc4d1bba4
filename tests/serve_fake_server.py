"""A real uvicorn serving the real app over the fake NLU (for the process tests):

    python tests/serve_fake_server.py --store FILE|postgresql://... [--port 0] [--slow-ms N]
"""
from __future__ import annotations

import argparse
import time

from dialog_fakes import FakeNLU, WordClarifier

from dialog_agent.serve.app import create_app
from dialog_agent.serve.batching import BatchingNLU
from dialog_agent.serve.factory import manager_factory
from dialog_agent.serve.server import address, bind, serve
from dialog_agent.serve.settings import ServeSettings
from dialog_agent.serve.stores import open_store


class SlowNLU(FakeNLU):
    """The fake NLU taking `seconds` per call, like a model would (so a kill lands mid-turn)."""

    def __init__(self, seconds: float) -> None:
        super().__init__()
        self.seconds = seconds

    def predict_detailed(self, sources, *, num_beams: int = 4):
        time.sleep(self.seconds)
        return super().predict_detailed(sources, num_beams=num_beams)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--store", required=True)
    parser.add_argument("--port", type=int, default=0)
    parser.add_argument("--slow-ms", type=float, default=0.0)
    parser.add_argument("--token", default=None)
    args = parser.parse_args()
    store = open_store(args.store)
    nlu = BatchingNLU(SlowNLU(args.slow_ms / 1000))
    app = create_app(manager_factory(nlu, WordClarifier(), store), store,
                     ServeSettings(token=args.token, lock_timeout_s=30))
    sock = bind("127.0.0.1", args.port)
    print(f"fake server listening on {address(sock)}", flush=True)
    serve(app, sock, on_stop=store.close)
    print("fake server stopped", flush=True)


if __name__ == "__main__":
    main()
