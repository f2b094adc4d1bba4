"""Benchmark `dialog-agent serve`: a real uvicorn on 127.0.0.1, 1 client then N clients.

Target (issue 20): on 2 cores, N=16 clients reach >= 3x the turns/s of 1 client in the same
run, with 0 errors and 0 lost turns. Each client runs clarification dialogs in its own
conversation on a demo scene ("bring me that cup" on two pointed cups -> "Which cup do you
mean?" -> "the red one" -> an API call). Afterwards the server is stopped and the store
file is read: every turn a client got an answer for must be in it, in order.

    dialog-agent bench serve [--clients 16] [--turns 20] [--model NAME|DIR]

`--turns` is per client. The server runs in a child process (`dialog-agent serve`), so the
numbers include HTTP, JSON, the store's writes and the micro-batched NLU.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dialog_agent.bench.dialog import CLARIFICATIONS, QUERIES, percentile
from dialog_agent.bench.support import BenchError, script_main
from dialog_agent.flag_ranges import count, threads
from dialog_agent.paths import MODEL_HELP

TARGET_RATIO = 3.0


@dataclass
class ClientRun:
    """What one client did: latencies of answered turns, errors, and the texts the server
    acknowledged per conversation (to check against the store)."""

    latencies_ms: list[float] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    acknowledged: dict[str, list[str]] = field(default_factory=dict)
    api_calls: int = 0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--clients", type=count(1, 256), default=16, help="concurrent clients (default 16)")
    parser.add_argument("--turns", type=count(1, 100_000), default=20, help="turns per client (default 20)")
    parser.add_argument("--warmup", type=count(0, 10_000), default=6, help="untimed turns first (default 6)")
    parser.add_argument("--scene", default="kitchen_table", help="demo scene (default kitchen_table)")
    parser.add_argument("--point", default="3,4", help="ids pointed at (default 3,4: the two cups)")
    parser.add_argument("--model", default=None, metavar="NAME|DIR", help=MODEL_HELP)
    parser.add_argument("--threads", type=threads(), default=1, help="the server's torch threads (default 1)")


def _client(url: str, scene: str, pointed: list[int], turns: int, offset: int,
            run: ClientRun, barrier: threading.Barrier) -> None:
    from dialog_agent.client import DialogClient, DialogClientError

    with DialogClient(url, timeout_s=60) as client:
        try:
            cid = client.start(scene=scene)
            client.perceive(cid, pointed=pointed)
        except DialogClientError as error:
            run.errors.append(str(error))
            barrier.wait()
            return
        said = run.acknowledged.setdefault(cid, [])
        barrier.wait()
        step = offset
        for _ in range(turns):
            text = (QUERIES[step // 2 % len(QUERIES)] if step % 2 == 0
                    else CLARIFICATIONS[step // 2 % len(CLARIFICATIONS)])
            started = time.perf_counter()
            try:
                reply = client.say(cid, text)
            except DialogClientError as error:
                run.errors.append(str(error))
                continue
            run.latencies_ms.append((time.perf_counter() - started) * 1000)
            said.append(text)
            run.api_calls += reply["kind"] == "api_call"
            # A query resolved at once needs no clarification: the next turn is a query.
            step += 1 if not (step % 2 == 0 and reply["kind"] != "question") else 2


def _phase(url: str, args: argparse.Namespace, clients: int, turns: int,
           pointed: list[int]) -> tuple[ClientRun, float]:
    runs = [ClientRun() for _ in range(clients)]
    barrier = threading.Barrier(clients + 1)
    threads = [threading.Thread(target=_client, args=(url, args.scene, pointed, turns, 2 * i,
                                                      runs[i], barrier), daemon=True)
               for i in range(clients)]
    for thread in threads:
        thread.start()
    barrier.wait()  # every client has its conversation: time the turns only
    started = time.perf_counter()
    for thread in threads:
        thread.join()
    elapsed = time.perf_counter() - started
    merged = ClientRun()
    for run in runs:
        merged.latencies_ms += run.latencies_ms
        merged.errors += run.errors
        merged.acknowledged.update(run.acknowledged)
        merged.api_calls += run.api_calls
    return merged, elapsed


def _lost(store_path: Path, acknowledged: dict[str, list[str]]) -> tuple[int, int]:
    """(acknowledged turns, those not in the store in the order they were answered)."""
    from dialog_agent.dialog.state import USER_SAID
    from dialog_agent.dialog.store import ConversationStore

    total = lost = 0
    with ConversationStore(store_path, create=False) as store:
        for cid, texts in acknowledged.items():
            total += len(texts)
            conv = store.load(cid)
            stored = [e.data.get("text") for e in conv.events if e.kind == USER_SAID] if conv else []
            lost += sum(1 for a, b in zip(texts, stored) if a != b) + max(0, len(texts) - len(stored))
    return total, lost


def run(args: argparse.Namespace) -> int:
    from dialog_agent.serve.process import ServerProcess
    from dialog_agent.serve.scenes import demo_scene

    if args.clients < 2 or args.turns < 2:
        raise BenchError("--clients and --turns must be at least 2")
    try:
        demo_scene(args.scene)
        pointed = [int(v) for v in args.point.split(",") if v.strip()]
    except ValueError as error:
        raise BenchError(f"--scene/--point: {error}") from None
    folder = tempfile.mkdtemp(prefix="bench-serve-")
    store_path = Path(folder) / "bench.db"
    command = [sys.executable, "-m", "cli.main", "serve", "--port", "0", "--store",
               str(store_path), "--threads", str(args.threads)]
    if args.model:
        command += ["--model", args.model]
    server = ServerProcess(command, env={"OMP_NUM_THREADS": str(args.threads)})
    try:
        server.start()
    except RuntimeError as error:
        raise BenchError(str(error)) from None
    try:
        _phase(server.url, args, 1, args.warmup, pointed)  # load, first-call costs
        one, one_s = _phase(server.url, args, 1, args.turns, pointed)
        many, many_s = _phase(server.url, args, args.clients, args.turns, pointed)
    finally:
        code = server.stop()
    if code != 0:
        raise BenchError(f"the server exited with {code} ({' | '.join(server.output[-3:])})")
    rows = []
    for name, result, seconds in (("1 client", one, one_s),
                                  (f"{args.clients} clients", many, many_s)):
        total, lost = _lost(store_path, result.acknowledged)
        rate = len(result.latencies_ms) / seconds if seconds else 0.0
        rows.append((name, len(result.latencies_ms), rate, percentile(result.latencies_ms, 50),
                     percentile(result.latencies_ms, 95), len(result.errors), lost, total,
                     result.api_calls))
    _print(args, rows, many)
    ratio = rows[1][2] / rows[0][2] if rows[0][2] else 0.0
    ok = ratio >= TARGET_RATIO and all(row[5] == 0 and row[6] == 0 for row in rows)
    print(f"  throughput ratio {args.clients} clients / 1 client: {ratio:.2f}x "
          f"({'meets' if ok else 'MISSES'} the target: >= {TARGET_RATIO:.0f}x, 0 errors, 0 lost)")
    try:
        load = os.getloadavg()[0]
        print(f"  load average (1 min) at the end: {load:.2f} on {os.cpu_count()} CPUs")
    except OSError:
        pass
    return 0


def _print(args: argparse.Namespace, rows: list[tuple[Any, ...]], many: ClientRun) -> None:
    print(f"serve benchmark: real uvicorn on 127.0.0.1, scene {args.scene} pointed "
          f"{args.point}, {args.turns} turns per client, server threads {args.threads}")
    print(f"  {'clients':<11} {'turns':>6} {'turns/s':>8} {'p50 ms':>8} {'p95 ms':>8} "
          f"{'errors':>6} {'lost':>5} {'api calls':>9}")
    for name, turns, rate, p50, p95, errors, lost, total, calls in rows:
        print(f"  {name:<11} {turns:>6} {rate:>8.1f} {p50:>8.1f} {p95:>8.1f} {errors:>6} "
              f"{lost:>5} {calls:>9}")
    for error in many.errors[:3]:
        print(f"  error: {error}")


def main(argv: list[str] | None = None) -> int:
    return script_main("bench serve", __doc__.splitlines()[0], add_arguments, run, argv)


if __name__ == "__main__":
    sys.exit(main())
