"""`dialog-agent conversations list|show|export`: what a chat `--store FILE|URL` has kept.

    dialog-agent conversations list --store chats.db
    dialog-agent conversations show --store chats.db ID        # the transcript
    dialog-agent conversations export --store chats.db [ID] [--out FILE]   # JSON, all without ID
    dialog-agent conversations export --store chats.db --stories ID... [--out DIR]   # story YAML

`--store postgresql://user@host/dbname` reads a PostgreSQL store instead of a file.
The JSON export is `ConversationState.to_dict()`: the data `chat --conversation ID` continues
from. `--stories` writes one story file per conversation (`dialog_agent/stories/export.py`)
that `dialog-agent test` replays.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

from cli.errors import CliError
from dialog_agent.dialog.transcript import transcript


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "conversations", help="list, show or export the conversations a chat --store kept",
        description="List, show or export stored conversations (the SQLite file given to "
        "chat --store, or its postgresql:// URL).")
    actions = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    listing = actions.add_parser("list", help="one line per conversation, newest first")
    show = actions.add_parser("show", help="the transcript of one conversation")
    show.add_argument("id", help="the conversation id (as the chat printed it)")
    export = actions.add_parser("export", help="one conversation (or all) as JSON")
    export.add_argument("id", nargs="?", help="the conversation id (default: all of them)")
    export.add_argument("--out", metavar="FILE|DIR", help="write the JSON here instead of "
                        "stdout; with --stories the folder for the story files (default: .)")
    export.add_argument("--stories", nargs="+", metavar="ID",
                        help="write each of these conversations as a story YAML "
                        "(conversation-ID.yaml) that dialog-agent test replays")
    export.add_argument("--scene", metavar="NAME|FILE",
                        help="with --stories: the scene for a conversation that kept none")
    for action in (listing, show, export):
        action.add_argument("--store", metavar="FILE|URL", required=True,
                            help="the SQLite file or postgresql:// URL, as given to chat --store")
    parser.set_defaults(func=run)


def _stamp(seconds: float) -> str:
    return time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(seconds)) if seconds else "-"


def _export_stories(store, args: argparse.Namespace) -> None:
    """Each conversation of --stories as a story file in --out (all checked first, so a
    bad id writes nothing)."""
    from pathlib import Path

    from dialog_agent.chat.safe_text import clean
    from dialog_agent.dialog.store import StoreError
    from dialog_agent.stories.export import ExportError, story_file_name, story_of, write_story

    if args.id:
        raise CliError(f"export --stories takes the ids after --stories, not {clean(args.id)!r} "
                       "before it")
    out = Path(args.out or ".")
    scene = None
    if args.scene:
        from dialog_agent.dialog.held_in import scene_reference
        from dialog_agent.scenes import resolve_scene

        try:
            scene = scene_reference(resolve_scene(args.scene))
        except ValueError as error:
            raise CliError(f"--scene {clean(error, limit=300)}") from None
    stories = []
    for cid in dict.fromkeys(args.stories):
        conversation = store.load(cid)
        if conversation is None:
            raise StoreError(f"{args.store}: no conversation {cid!r}")
        try:
            stories.append((story_of(conversation, scene), out / story_file_name(cid)))
        except ExportError as error:
            raise CliError(clean(error, limit=300)) from None
    for story, path in stories:
        try:
            print(f"wrote {clean(write_story(story, path))}")
        except ExportError as error:
            raise CliError(clean(error, limit=300)) from None


def _grounding(turn: dict) -> str:
    """`  grounded object: #4 cup (green) box [...]` for a call: which object it acts on, so
    a correction ("no, the other one") shows as the other object."""
    from dialog_agent.cache import SeenObject
    from dialog_agent.chat.render import describe_entry, format_bbox
    from dialog_agent.chat.session import chat_sentence

    if turn.get("kind") != "api_call":
        return ""
    parts = []
    for key, name in (("grounded", "grounded"), ("second", "second_grounded")):
        if not turn.get(key):
            continue
        try:
            entry = SeenObject.from_dict(turn[key])
        except (KeyError, TypeError, ValueError):
            continue
        parts.append(f"{chat_sentence(name)}: {describe_entry(entry)} box {format_bbox(entry.bbox)}")
    if not parts and turn.get("api_call") and "#" not in str(turn.get("api_call")):
        parts.append(chat_sentence("no_grounded"))
    return "".join(f"  {part}" for part in parts)


def run(args: argparse.Namespace) -> int:
    """Read-only: a store in a folder without write access is read, and never changed.
    A damaged store (quick_check) is an error; unreadable rows are named on stderr, the
    others still listed or exported, and the exit code is 1."""
    from dialog_agent.chat.safe_text import clean
    from dialog_agent.dialog.store import PartialExport, StoreError
    from dialog_agent.dialog.stores import open_store

    problems: list[str] = []
    try:
        with open_store(args.store, read_only=True) as store:
            if args.action == "list":
                problems = _list(store, args.store, clean)
            elif args.action == "show":
                conversation = store.load(args.id)
                if conversation is None:
                    raise StoreError(f"{args.store}: no conversation {args.id!r}")
                print(f"conversation {clean(conversation.id)} ({conversation.state.value}, "
                      f"{len(conversation.turns)} turns)")
                for line in transcript(conversation, _grounding):
                    print(clean(line))
            elif args.stories:
                _export_stories(store, args)
            elif args.scene:
                raise CliError("--scene goes with --stories (the scene of a story export)")
            else:
                problems = _export(store, args, clean, PartialExport)
    except StoreError as error:
        raise CliError(clean(error, limit=300)) from None
    except OSError as error:
        raise CliError(clean(f"{args.out or args.store}: {error.strerror or error}")) from None
    for problem in problems:
        print(clean(f"error: {args.store}: {problem}", limit=300), file=sys.stderr)
    return 1 if problems else 0


def _list(store, name: str, clean) -> list[str]:  # noqa: ANN001 (a Store, safe_text.clean)
    store.check_integrity()
    rows = store.list()
    if not rows:
        print(f"{clean(name)}: no conversations")
    problems = []
    for item in rows:
        if item.problem is not None:
            problems.append(f"conversation {item.id!r} cannot be read ({item.problem})")
            continue
        print(f"{clean(item.id)}\t{clean(item.state)}\t{item.turns} turns\t"
              f"{_stamp(item.updated_at)}\t{clean(item.original_query or '', limit=60)}")
    return problems


def _export(store, args: argparse.Namespace, clean, partial: type) -> list[str]:  # noqa: ANN001
    from dialog_agent.dialog.store import write_export

    problems: list[str] = []
    try:
        exported = store.export_json(args.id)
    except partial as error:  # the readable ones are exported, the others named
        exported, problems = error.exported, error.problems
    if args.out:
        write_export(args.out, exported)
        print(f"wrote {clean(args.out)}")
    else:
        print(json.dumps(exported, indent=2, ensure_ascii=True))
    return problems
