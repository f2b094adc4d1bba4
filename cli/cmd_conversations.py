"""`dialog-agent conversations list|show|export`: what a chat `--store FILE|URL` has kept.

    dialog-agent conversations list --store chats.db
    dialog-agent conversations show --store chats.db ID        # the transcript
    dialog-agent conversations export --store chats.db [ID] [--out FILE]   # JSON, all without ID

`--store postgresql://user@host/dbname` reads a PostgreSQL store instead of a file.
The export is `ConversationState.to_dict()`: the data `chat --conversation ID` continues from.
"""
from __future__ import annotations

import argparse
import json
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
    export.add_argument("--out", metavar="FILE", help="write the JSON here instead of stdout")
    for action in (listing, show, export):
        action.add_argument("--store", metavar="FILE|URL", required=True,
                            help="the SQLite file or postgresql:// URL, as given to chat --store")
    parser.set_defaults(func=run)


def _stamp(seconds: float) -> str:
    return time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(seconds)) if seconds else "-"


def run(args: argparse.Namespace) -> int:
    from dialog_agent.chat.safe_text import clean
    from dialog_agent.dialog.store import StoreError
    from dialog_agent.dialog.stores import open_store

    try:
        with open_store(args.store, create=False) as store:
            if args.action == "list":
                rows = store.list()
                if not rows:
                    print(f"{clean(args.store)}: no conversations")
                for item in rows:
                    print(f"{clean(item.id)}\t{clean(item.state)}\t{item.turns} turns\t"
                          f"{_stamp(item.updated_at)}\t{clean(item.original_query or '', limit=60)}")
            elif args.action == "show":
                conversation = store.load(args.id)
                if conversation is None:
                    raise StoreError(f"{args.store}: no conversation {args.id!r}")
                print(f"conversation {clean(conversation.id)} ({conversation.state.value}, "
                      f"{len(conversation.turns)} turns)")
                for line in transcript(conversation):
                    print(clean(line))
            elif args.out:
                store.write_json(args.out, args.id)
                print(f"wrote {clean(args.out)}")
            else:
                print(json.dumps(store.export_json(args.id), indent=2, ensure_ascii=True))
    except StoreError as error:
        raise CliError(clean(error, limit=300)) from None
    except OSError as error:
        raise CliError(clean(f"{args.out or args.store}: {error.strerror or error}")) from None
    return 0
