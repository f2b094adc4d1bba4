"""`dialog-agent chat` in a child process with a fake NLU, for the store's fault tests and
the chat's stdin tests: the real command line, session, store and console; only the model
is replaced (dialog_fakes.FakeNLU), so a turn takes milliseconds.

    python tests/chat_child.py BUSY_TIMEOUT_S chat --store FILE --conversation ID ...
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from dialog_fakes import FakeNLU  # noqa: E402

from cli.main import main  # noqa: E402
from dialog_agent.chat import app  # noqa: E402
from dialog_agent.dialog.store import ConversationStore  # noqa: E402

if __name__ == "__main__":
    ConversationStore.__init__.__kwdefaults__["busy_timeout_s"] = float(sys.argv[1])
    app._load_nlu = lambda model_dir, threads=1, domain=None: FakeNLU()
    sys.exit(main(sys.argv[2:]))
