"""`dialog-agent chat` in a child process with a stand-in NLU, for the store's fault runs:
the real command line, session, store and console; only the model is replaced, so a turn
takes milliseconds.

    python -m tools.faults.chat_child BUSY_TIMEOUT_S chat --store FILE --conversation ID ...
"""
from __future__ import annotations

import sys

from cli.main import main
from dialog_agent.chat import app
from dialog_agent.nlu.base import MeaningNLU
from dialog_agent.dialog.store import ConversationStore


class OpenNLU(MeaningNLU):
    """Reads "open the fridge" as `open fridge`: the fault runs only open things."""

    resolve_hints = False

    def meaning(self, source) -> str:
        words = source.utterance.lower().split() or ["fridge"]
        return f"open {words[-1]}"


if __name__ == "__main__":
    ConversationStore.__init__.__kwdefaults__["busy_timeout_s"] = float(sys.argv[1])
    app._load_nlu = lambda model_dir, threads=1, domain=None: OpenNLU()
    sys.exit(main(sys.argv[2:]))
