"""Fault scenarios for the conversation store, each against real chat processes
(tools/faults/chat_child.py: the real command line with a stand-in model): kill -9 in the middle of
turns, a lock held by another process, the file corrupted mid-chat, and two chats writing
one conversation (on a SQLite file, or on PostgreSQL with `two_writers(folder, url)`).
Each returns counts; `lost` is the number of turns the user saw that are
neither in the store nor in the rescue file the chat wrote when it could not save.

Used by tests/test_store_faults.py (a few rounds) and `python -m tools.fuzz store-faults` (many).
"""
from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]  # the checkout
SHOWN = "API call"  # the first line of every call panel, printed after the turn is saved
LOCKER = ("import sqlite3, sys\n"
          "db = sqlite3.connect(sys.argv[1], isolation_level=None, timeout=10)\n"
          "db.execute('BEGIN EXCLUSIVE')\n"
          "print('locked', flush=True)\n"
          "sys.stdin.readline()\n"
          "db.execute('COMMIT')\n")


def _env() -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT), COLUMNS="120", PYTHONUNBUFFERED="1")
    env.pop("DIALOG_AGENT_LOG_DIR", None)
    return env


def stored_turns(store: Path | str, cid: str) -> int:
    from dialog_agent.dialog.stores import open_store

    with open_store(str(store), create=False) as reader:
        conversation = reader.load(cid)
    return len(conversation.turns) if conversation is not None else 0


class Chat:
    """A chat process: type lines, wait for shown turns, read what it printed."""

    def __init__(self, store: Path | str, cid: str, busy_s: float = 0.2,
                 temp: Path | None = None) -> None:
        env = _env() if temp is None else dict(_env(), TMPDIR=str(temp))  # its rescue files
        self.process = subprocess.Popen(
            [sys.executable, "-m", "tools.faults.chat_child", str(busy_s), "chat", "--store", str(store),
             "--conversation", cid],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            text=True, env=env, cwd=str(ROOT), bufsize=1)
        self.output: list[str] = []
        self.shown = 0

    def type(self, *lines: str) -> None:
        for line in lines:
            self.process.stdin.write(line + "\n")
        self.process.stdin.flush()

    def wait_shown(self, count: int, timeout_s: float = 30.0) -> None:
        deadline = time.monotonic() + timeout_s
        while self.shown < count:
            if time.monotonic() > deadline:
                raise TimeoutError(f"chat showed {self.shown} turns, expected {count}")
            line = self.process.stdout.readline()
            if not line:
                raise RuntimeError("chat ended early: " + self.process.stderr.read())
            self.output.append(line)
            self.shown += SHOWN in line

    def wait_text(self, text: str, timeout_s: float = 30.0) -> None:
        deadline = time.monotonic() + timeout_s
        while text not in self.text:
            if time.monotonic() > deadline:
                raise TimeoutError(f"chat never printed {text!r}")
            line = self.process.stdout.readline()
            if not line:
                raise RuntimeError("chat ended early: " + self.process.stderr.read())
            self.output.append(line)
            self.shown += SHOWN in line

    def kill(self) -> None:
        self.process.send_signal(signal.SIGKILL)
        self.finish()

    def finish(self) -> int:
        """Close its input (the user's Ctrl-D) and collect everything it printed."""
        try:
            self.process.stdin.close()
        except (BrokenPipeError, OSError):
            pass
        # Read through the pipe objects: communicate() would skip what readline() buffered.
        out = self.process.stdout.read()
        self.err = self.process.stderr.read()
        self.output.extend(out.splitlines(keepends=True))
        self.shown += out.count(SHOWN)
        return self.process.wait(timeout=60)

    @property
    def text(self) -> str:
        """Everything printed, with the terminal's line wrapping undone (one space)."""
        return " ".join(line.rstrip("\n") for line in self.output)


def rescued_turns(store: Path | str, cid: str, temp: Path | None = None) -> int:
    """Turns in the rescue file a chat wrote: beside a store file, else in its temp folder."""
    if isinstance(store, Path):
        path = store.parent / f"{store.name}.unsaved-{cid}.json"
    else:
        path = temp / f"conversations.unsaved-{cid}.json"
    return len(json.loads(path.read_text())["turns"]) if path.exists() else 0


def kill_mid_turn(folder: Path, rng: random.Random) -> dict[str, int]:
    """Many turns typed at once; kill -9 after a random number were shown."""
    store, cid = folder / "kill.db", "k"
    chat = Chat(store, cid)
    chat.type(*["open the fridge"] * 400)
    chat.wait_shown(rng.randint(1, 40))
    time.sleep(rng.random() * 0.01)  # land anywhere in the next turn
    chat.kill()
    stored = stored_turns(store, cid)
    return {"shown": chat.shown, "stored": stored, "lost": max(0, chat.shown - stored),
            "extra_saved": max(0, stored - chat.shown)}


def lock_held(folder: Path, quit_at_end: bool) -> dict[str, int]:
    """Another process holds the write lock for two turns; then it lets go. The chat ends
    by kill -9 after one more turn, or (quit_at_end) by the user quitting while the lock is
    held again."""
    store, cid = folder / "lock.db", "l"
    chat = Chat(store, cid)
    chat.type("open the fridge")
    chat.wait_shown(1)
    locker = subprocess.Popen([sys.executable, "-c", LOCKER, str(store)], text=True,
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    assert locker.stdout.readline().strip() == "locked"
    chat.type("open the door", "open the window")
    chat.wait_shown(3)
    locker.communicate("\n", timeout=30)
    chat.type("open the drawer")
    chat.wait_shown(4)
    chat.wait_text("Saved again")
    if quit_at_end:
        locker = subprocess.Popen([sys.executable, "-c", LOCKER, str(store)], text=True,
                                  stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        assert locker.stdout.readline().strip() == "locked"
        chat.type("open the oven")
        chat.wait_shown(5)
        code = chat.finish()
        locker.communicate("\n", timeout=30)
    else:
        chat.kill()
        code = -9
    stored, rescued = stored_turns(store, cid), rescued_turns(store, cid)
    told, recovered = chat.text.count("Not saved:"), chat.text.count("Saved again")
    return {"shown": chat.shown, "stored": stored, "rescued": rescued, "told_not_saved": told,
            "recovered": recovered, "exit_code": code,
            "lost": max(0, chat.shown - max(stored, rescued))}


def lock_before_start(folder: Path) -> dict[str, object]:
    store = folder / "early.db"
    Chat(store, "e").finish()  # create the store
    locker = subprocess.Popen([sys.executable, "-c", LOCKER, str(store)], text=True,
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    assert locker.stdout.readline().strip() == "locked"
    started = time.monotonic()
    chat = Chat(store, "e", busy_s=2.0)
    code = chat.finish()
    seconds = time.monotonic() - started
    locker.communicate("\n", timeout=30)
    return {"exit_code": code, "seconds": round(seconds, 1), "message": chat.err.strip()}


def corrupted(folder: Path) -> dict[str, int]:
    """The store file is overwritten with junk after the first turn."""
    store, cid = folder / "junk.db", "j"
    chat = Chat(store, cid)
    chat.type("open the fridge")
    chat.wait_shown(1)
    with open(store, "r+b") as handle:
        handle.write(b"this is no database any more " * 200)
    for path in (store.with_name(store.name + "-wal"), store.with_name(store.name + "-shm")):
        if path.exists():
            path.write_bytes(b"junk" * 100)
    chat.type("open the door", "open the window")
    chat.wait_shown(3)
    code = chat.finish()
    told = chat.text.count("Not saved:")
    rescued = rescued_turns(store, cid)
    return {"shown": chat.shown, "told_not_saved": told, "rescued": rescued,
            "exit_code": code, "lost": max(0, chat.shown - rescued)}


def two_writers(folder: Path, url: str | None = None) -> dict[str, int]:
    """Chat A and chat B on one conversation, turns interleaved (in a SQLite file in
    `folder`, or in the PostgreSQL database at `url`)."""
    store, cid = url or folder / "two.db", "t"
    a = Chat(store, cid, temp=folder)
    a.type("open the fridge")
    a.wait_shown(1)
    b = Chat(store, cid, temp=folder)  # resumes the conversation A is in
    b.type("open the door")
    b.wait_shown(1)
    a.type("open the window")  # A's copy is old now: refused, not written over B's
    a.wait_shown(2)
    b.type("open the drawer")
    b.wait_shown(2)
    code_a, code_b = a.finish(), b.finish()
    refused = a.text.count("Not saved:") if "changed by another chat" in a.text else 0
    stored, rescued = stored_turns(store, cid), rescued_turns(store, cid, folder)
    # A's refused turn is in A's rescue file; every turn B showed is in the store.
    return {"shown": a.shown + b.shown, "stored": stored, "rescued_from_a": rescued,
            "refused": refused, "exit_a": code_a, "exit_b": code_b,
            "lost": max(0, b.shown + 1 - stored) + max(0, a.shown - rescued)}
