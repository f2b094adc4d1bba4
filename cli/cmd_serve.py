"""`dialog-agent serve`: the dialog manager as an HTTP service for a robot (docs/serve.md).

    dialog-agent serve [--host 127.0.0.1] [--port 5005] [--store FILE|postgresql://...]
                       [--model NAME|DIR] [--token T] [--cors ORIGIN]

Prints the address, the model and the store, then serves until Ctrl-C / SIGTERM (turns in
flight are finished and saved).
"""
from __future__ import annotations

import argparse
import os
import sys

from cli.domain_option import add_domain_option, load_domain_option, model_label
from cli.errors import CliError
from dialog_agent.clarifiers import CLARIFIER_KINDS
from dialog_agent.flag_ranges import int_in, threads
from dialog_agent.paths import MODEL_HELP
from dialog_agent.serve.settings import DEFAULT_HOST, DEFAULT_PORT, TOKEN_ENV, ServeSettings
from dialog_agent.speech.confidence_flag import add_confidence_option


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "serve", help="serve dialogs over HTTP + WebSocket (for a robot)",
        description="Serve the dialog manager over HTTP and WebSocket (docs/serve.md).")
    parser.add_argument("--host", default=DEFAULT_HOST,
                        help=f"address to listen on (default {DEFAULT_HOST}; anything else "
                        "needs --token)")
    parser.add_argument("--port", type=int_in(0, 65535), default=DEFAULT_PORT,
                        help=f"port (default {DEFAULT_PORT}; 0 picks a free one)")
    parser.add_argument("--store", metavar="FILE|postgresql://...", default=None,
                        help="where conversations are kept: an SQLite file or a PostgreSQL "
                        "URL (default: in memory, gone at exit)")
    parser.add_argument("--model", default=None, metavar="NAME|DIR", help=MODEL_HELP)
    add_domain_option(parser, default_help="the model's own; without --model a shipped domain "
                      "runs on its own model (one domain per server)")
    parser.add_argument("--token", default=None,
                        help=f"require 'Authorization: Bearer T' on every request "
                        f"(default: ${TOKEN_ENV} if set)")
    parser.add_argument("--cors", action="append", default=[], metavar="ORIGIN",
                        help="allow browser requests from ORIGIN (repeatable; default none)")
    parser.add_argument("--clarifier", choices=CLARIFIER_KINDS, default=CLARIFIER_KINDS[0])
    parser.add_argument("--threads", type=threads(), default=1, metavar="N",
                        help="CPU threads of the NLU (default 1)")
    parser.add_argument("--access-log", action="store_true", help="log every request")
    add_confidence_option(parser, ServeSettings.min_confidence)  # for POST .../audio
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from dialog_agent.serve.security import BindRefused, check_bind, check_token
    from dialog_agent.serve.server import BindError, address, bind, serve
    from dialog_agent.serve.stores import describe_store, open_store
    from dialog_agent.dialog.store import StoreError

    token = args.token if args.token is not None else os.environ.get(TOKEN_ENV) or None
    try:
        if token is not None:
            check_token(token)
        check_bind(args.host, token)
    except (BindRefused, ValueError) as error:
        raise CliError(str(error)) from None
    if not 0 <= args.port <= 65535:
        raise CliError(f"--port: expected 0-65535, got {args.port}")
    try:
        sock = bind(args.host, args.port)
    except BindError as error:
        raise CliError(str(error)) from None
    try:
        store = open_store(args.store)
    except (StoreError, OSError) as error:
        sock.close()
        raise CliError(f"--store: {error}") from None
    try:
        app = _app(args, store, token)
    except BaseException:
        store.close()
        sock.close()
        raise
    print(f"dialog-agent serve: listening on {address(sock)}", flush=True)
    print(f"  model: {model_label(args.model, args.domain)}", flush=True)
    print(f"  store: {describe_store(args.store)}", flush=True)
    print(f"  token: {'required' if token else 'none (loopback only)'}"
          f"{'; CORS: ' + ', '.join(args.cors) if args.cors else ''}", flush=True)
    serve(app, sock, access_log=args.access_log, on_stop=store.close)
    print("dialog-agent serve: stopped", file=sys.stderr, flush=True)
    return 0


def _app(args: argparse.Namespace, store, token: str | None):
    from dialog_agent.clarifiers import make_clarifier
    from dialog_agent.serve.app import create_app
    from dialog_agent.serve.factory import load_service_nlu, manager_factory
    from dialog_agent.serve.settings import ServeSettings
    from dialog_agent.serve.stores import describe_store

    try:
        nlu = load_service_nlu(args.model, args.threads, load_domain_option(args.domain)
                               if args.domain is not None else None)
    except (OSError, ValueError) as error:
        raise CliError(f"cannot load the NLU model ({model_label(args.model, args.domain)}): {error}") from None
    settings = ServeSettings(token=token, cors_origins=tuple(args.cors),
                             model_name=model_label(args.model, args.domain),
                             store_name=describe_store(args.store), domain=nlu.domain,
                             min_confidence=args.min_confidence)
    try:
        clarifier = make_clarifier(kind=args.clarifier, domain=nlu.domain)
    except (OSError, ValueError, RuntimeError) as error:
        raise CliError(f"--clarifier {args.clarifier}: cannot be used ({error})") from None
    make = manager_factory(nlu, clarifier, store)
    return create_app(make, store, settings)
