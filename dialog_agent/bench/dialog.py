"""Benchmark one dialog turn (NLU + clarifier + state update) with the embedded defaults.

Target (issue 4): p95 <= 50 ms per turn on 2 CPU cores. A turn is one `manager.say(...)`:
a query that gets a follow-up question ("bring me that cup" on two pointed cups), or the
clarification that resolves it ("the green one": clarifier on the crops + NLU re-run on the
original query). Both kinds are timed; the NLU and clarifier shares are reported too.

    python scripts/bench_dialog.py [--turns 200] [--scene kitchen_table] [--model DIR]
    dialog-agent bench dialog [same options]

Threads: one turn is one short sequence, so torch's intra-op threads buy nothing; on a
shared 2-core machine 2 threads made beam-4 turns 5-100x slower (OpenMP spinning against
other processes), 1 thread kept them at ~20 ms. Hence `--threads 1` by default.

`--nlu keyword` swaps the model for a keyword stand-in (not a model) to time the manager and
clarifier alone, e.g. before the embedded model exists.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from dialog_agent.bench.support import BenchError, script_main
from dialog_agent.clarifiers import CLARIFIER_KINDS
from dialog_agent.flag_ranges import BEAMS, count, threads
from dialog_agent.nlu.base import MeaningNLU
from dialog_agent.paths import MODEL_HELP

TARGET_P95_MS = 50.0
QUERIES = ("bring me that cup", "wash this cup", "give me that cup please",
           "pour the milk into that cup", "bring me this", "take that")
CLARIFICATIONS = ("the red one", "the green one", "the left one", "the right one",
                  "the red cup", "the green cup")



class KeywordNLU(MeaningNLU):
    """A stand-in that reads a keyword meaning and lets `decide` decide it (no model)."""

    VERBS = {"bring": "carry", "give": "carry", "wash": "wash", "pour": "pour", "take": "take"}
    resolve_hints = False

    def meaning(self, source) -> str:
        from dialog_agent.domains import kitchen_domain

        words = source.utterance.lower().split()
        verb = next((self.VERBS[w] for w in words if w in self.VERBS), "take")
        slot = "#"
        for i, word in enumerate(words[:-1]):
            if word in ("this", "that") and words[i + 1] in kitchen_domain().labels:
                slot = "#" + words[i + 1]
        return f"pour milk, {slot}" if verb == "pour" else f"{verb} {slot}"


class Timed:
    """Wraps an object and adds the seconds spent in the named methods to `seconds`."""

    def __init__(self, inner: Any, methods: Sequence[str]) -> None:
        self._inner = inner
        self.seconds = 0.0
        for name in methods:
            if callable(getattr(inner, name, None)):
                setattr(self, name, self._wrap(getattr(inner, name)))

    def _wrap(self, method):
        def timed(*args, **kwargs):
            started = time.perf_counter()
            try:
                return method(*args, **kwargs)
            finally:
                self.seconds += time.perf_counter() - started
        return timed

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


def percentile(values: Sequence[float], q: float) -> float:
    """Nearest-rank percentile (no interpolation: a reported p95 is a measured turn)."""
    ordered = sorted(values)
    if not ordered:
        return float("nan")
    rank = max(1, int(-(-q * len(ordered) // 100)))  # ceil(q/100 * n)
    return ordered[min(rank, len(ordered)) - 1]


def summary(values_ms: Sequence[float]) -> dict[str, float]:
    return {
        "n": len(values_ms),
        "p50_ms": percentile(values_ms, 50),
        "p95_ms": percentile(values_ms, 95),
        "mean_ms": sum(values_ms) / len(values_ms) if values_ms else float("nan"),
        "max_ms": max(values_ms) if values_ms else float("nan"),
    }


def _load_average() -> float | None:
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return None


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--turns", type=count(1, 10**6), default=200, help="timed turns (default 200)")
    parser.add_argument("--warmup", type=count(0, 10**4), default=10, help="untimed turns first (default 10)")
    parser.add_argument("--scene", default="kitchen_table",
                        help="demo scene name or scene JSON file (default kitchen_table)")
    parser.add_argument("--point", default="3,4",
                        help="ids pointed at, comma-separated (default 3,4: the two cups)")
    parser.add_argument("--model", default=None, metavar="DIR|NAME", help=MODEL_HELP)
    parser.add_argument("--nlu", choices=("model", "keyword"), default="model",
                        help="'keyword' times the manager and clarifier without a model")
    parser.add_argument("--clarifier", choices=CLARIFIER_KINDS, default=CLARIFIER_KINDS[0])
    parser.add_argument("--beams", type=BEAMS, default=4, help="beam size (default 4)")
    parser.add_argument("--threads", type=threads(), default=1,
                        help="torch CPU threads (default 1: one short sequence gains nothing "
                             "from intra-op threads, and on a busy machine 2 threads spin)")
    parser.add_argument("--json", dest="json_out", default=None, help="write the numbers here")


def _load_nlu(args: argparse.Namespace) -> tuple[Any, str]:
    if args.nlu == "keyword":
        return KeywordNLU(), "keyword stand-in (no model)"
    import torch

    from dialog_agent.nlu.loading import load_nlu
    from dialog_agent.paths import nlu_model_dir

    torch.set_num_threads(args.threads)
    where = str(nlu_model_dir(args.model))
    try:
        return load_nlu(args.model), where
    except (ValueError, OSError) as error:
        missing = "embedded NLU model" if not args.model else "NLU model"
        raise BenchError(
            f"the {missing} cannot be loaded from {where} ({error}); train one "
            "(dialog-agent train) or pass --model DIR; --nlu keyword times the manager alone"
        ) from None


@dataclass
class _Samples:
    """What the timed turns measured (after the warm-up), in milliseconds."""

    times: dict[str, list[float]] = field(
        default_factory=lambda: {"query": [], "clarification": []})
    cpu_ms: list[float] = field(default_factory=list)  # process CPU time: the work itself
    nlu_ms: list[float] = field(default_factory=list)
    clarifier_ms: list[float] = field(default_factory=list)
    resolved: int = 0
    pairs: int = 0


def _scene_provider(args: argparse.Namespace) -> tuple[Any, list[int], Any]:
    """The scene, the pointed ids and a scene-file provider pointing at them."""
    from dialog_agent.perception.scene_file import SceneFileError, SceneFileProvider, load_scene
    from dialog_agent.scenes import resolve_scene

    try:
        scene = load_scene(resolve_scene(args.scene))
        pointed = [int(v) for v in args.point.split(",") if v.strip()]
        provider = SceneFileProvider(scene)
        provider.point(pointed, at=0.0)
    except (SceneFileError, ValueError) as error:
        raise BenchError(f"--scene/--point: {error}") from None
    return scene, pointed, provider


def _measure(args: argparse.Namespace, manager: Any, timed_nlu: Timed,
             timed_clarifier: Timed) -> _Samples:
    """Query / clarification pairs until `args.turns` turns are timed."""
    from dialog_agent.dialog.manager import DialogState

    cid = manager.start()
    samples = _Samples()
    done = timed = 0  # turns run / turns recorded (after the warm-up)
    pair = 0
    while timed < args.turns:
        if manager.state(cid).state not in (DialogState.IDLE, DialogState.RESOLVED,
                                             DialogState.GAVE_UP):
            manager.reset(cid)
        steps = (("query", QUERIES[pair % len(QUERIES)]),
                 ("clarification", CLARIFICATIONS[pair % len(CLARIFICATIONS)]))
        pair += 1
        for kind, text in steps:
            if kind == "clarification" and (
                    manager.state(cid).state is not DialogState.AWAITING_CLARIFICATION):
                break  # the query was resolved at once: nothing to clarify
            timed_nlu.seconds = timed_clarifier.seconds = 0.0
            started, cpu_started = time.perf_counter(), time.process_time()
            turn = manager.say(cid, text)
            elapsed = (time.perf_counter() - started) * 1000
            cpu = (time.process_time() - cpu_started) * 1000
            done += 1
            if done <= args.warmup:
                continue
            samples.times[kind].append(elapsed)
            samples.cpu_ms.append(cpu)
            samples.nlu_ms.append(timed_nlu.seconds * 1000)
            samples.clarifier_ms.append(timed_clarifier.seconds * 1000)
            if kind == "clarification":
                samples.pairs += 1
                samples.resolved += turn.kind == "api_call"
            timed += 1
            if timed >= args.turns:
                break
    return samples


def _print_table(result: dict[str, Any], scene_name: str) -> None:
    """The benchmark's table and its verdict against the target."""
    print(f"dialog turn benchmark: NLU {result['nlu']}, clarifier {result['clarifier']}, "
          f"scene {scene_name} pointed {result['pointed']}, beams {result['beams']}, "
          f"threads {result['threads']}")
    for key in ("all", "query", "clarification", "cpu_time", "nlu_share", "clarifier_share"):
        s = result[key]
        print(f"  {key:<16} n={s['n']:<4} p50 {s['p50_ms']:7.2f} ms   p95 {s['p95_ms']:7.2f} ms"
              f"   mean {s['mean_ms']:7.2f} ms   max {s['max_ms']:7.2f} ms")
    print(f"  clarifications that ended in an API call: {result['clarifications_resolved']}")
    if result["load_average_1m"] is not None:
        print(f"  load average (1 min) at the end: {result['load_average_1m']:.2f} "
              f"on {os.cpu_count()} CPUs")
    verdict = "meets" if result["all"]["p95_ms"] <= TARGET_P95_MS else "MISSES"
    print(f"  p95 {result['all']['p95_ms']:.2f} ms {verdict} the target of {TARGET_P95_MS:.0f} ms")


def run(args: argparse.Namespace) -> int:
    from dialog_agent.clarifiers import make_clarifier
    from dialog_agent.dialog.manager import DialogManager

    if args.turns < 2:
        raise BenchError("--turns must be at least 2")
    if args.beams < 1:
        raise BenchError("--beams must be at least 1")
    scene, pointed, provider = _scene_provider(args)
    nlu, nlu_name = _load_nlu(args)
    timed_nlu = Timed(nlu, ("predict", "predict_detailed"))
    clarifier = make_clarifier(kind=args.clarifier)
    timed_clarifier = Timed(clarifier, ("clarify",))
    timed_clarifier.name = getattr(clarifier, "name", args.clarifier)
    manager = DialogManager(timed_nlu, timed_clarifier, provider, num_beams=args.beams)
    samples = _measure(args, manager, timed_nlu, timed_clarifier)
    result = {
        "nlu": nlu_name,
        "clarifier": timed_clarifier.name,
        "scene": str(scene.path),
        "pointed": pointed,
        "beams": args.beams,
        "threads": args.threads,
        "all": summary(samples.times["query"] + samples.times["clarification"]),
        "query": summary(samples.times["query"]),
        "clarification": summary(samples.times["clarification"]),
        "cpu_time": summary(samples.cpu_ms),
        "nlu_share": summary(samples.nlu_ms),
        "clarifier_share": summary(samples.clarifier_ms),
        "clarifications_resolved": f"{samples.resolved}/{samples.pairs}",
        "target_p95_ms": TARGET_P95_MS,
        "load_average_1m": _load_average(),  # > threads: the numbers include CPU contention
    }
    _print_table(result, scene.name)
    if args.json_out:
        Path(args.json_out).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    return 0


def main(argv: list[str] | None = None) -> int:
    return script_main("bench_dialog.py", __doc__.splitlines()[0], add_arguments, run, argv)


if __name__ == "__main__":
    sys.exit(main())
