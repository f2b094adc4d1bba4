"""Benchmark: NLU latency per utterance and batch throughput, our NLU model vs T5 baselines.

    dialog-agent bench nlu [--quick] [--model DIR] [--threads N] [--cold-runs N]
    python scripts/bench_nlu.py [same options]

Our model (`--model DIR`: a T5 directory or a MiniLM-encoder one, whatever `load_nlu`
reads) runs the whole pipeline a caller gets (`predict_detailed`: source parsing,
tokenization, encoder, decoder, grammar check, rendering). The t5-small and t5-large
*architectures* (random weights, built from their configs: no download) run the standard
`model.generate` on inputs as long as a T5 model needs for the same sentences, and write as
many tokens as a T5 model needs for the meaning ours chose (forced with min/max new tokens;
a random model would otherwise stop at a random length). Those lengths are counted with the
SentencePiece vocabulary of our scratch T5 model (`T5_VOCABULARY`; the pretrained T5 one
cannot be downloaded here), on the label-free input `p | utterance` (the shorter one:
conservative for the baselines), so the baselines get the same work whichever of our models
is benched (only a different chosen meaning changes it). A model trained on full targets
writes longer outputs than our meanings ('t5-large full' counts those). Our model's own
token counts (`lengths()`: WordPiece pieces / pointer steps for MiniLM) are printed too.
t5-large is slow on 2 cores, so it gets few repetitions (fewer still with --quick).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Callable

from dialog_agent.bench.support import BenchError, script_main
from dialog_agent.flag_ranges import count, threads
from dialog_agent.nlu.base import NluPrediction
from dialog_agent.nlu.model_input import normalize_source
from dialog_agent.nlu.t5.encoding import SPIECE_FILE, Tokenizer, output_to_model_text
from dialog_agent.paths import EMBEDDED_NLU_DIR, MODEL_HELP

# The scratch T5 model's SentencePiece vocabulary counts the baselines' tokens, whichever
# model is benched; they read the shorter, label-free input.
T5_VOCABULARY = EMBEDDED_NLU_DIR / SPIECE_FILE
BASELINE_INPUT = "no-labels"

SOURCES = [
    "yes | apple | could you bring me that?",
    "yes | cup, cup | give me the cup",
    "no |  | open the fridge please",
    "yes | banana | I'm hungry, hand me this fruit",
    "no | bowl | wash the frying pan",
    "yes | bowl, cup | put the spoon in this",
    "yes | knife, fork, spoon | take that prong",
    "no |  | pour some milk into the bowl",
    "yes | bottle | pour this into the glass",
    "yes |  | pick up that thing",
    "yes | cell phone, remote | bring me the remote",
    "no | | turn on the oven",
    "yes | cup, bowl, cup | can you take this one?",
    "yes | orange | please peel this",
    "no |  | would you be so kind and cut the onion",
    "yes | wine glass | put that on the table",
]


T5_SMALL = dict(d_model=512, d_ff=2048, d_kv=64, num_heads=8, num_layers=6, num_decoder_layers=6, vocab_size=32128)
T5_LARGE = dict(d_model=1024, d_ff=4096, d_kv=64, num_heads=16, num_layers=24, num_decoder_layers=24,
                vocab_size=32128)


# Beam-4 p95 of t5-large over ours that the verdict asks for (issue 21: twice the 50x before).
TARGET_RATIO = 100


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(q * (len(ordered) - 1))))]


def _time(fn) -> float:
    started = time.perf_counter()
    fn()
    return time.perf_counter() - started


def _timed(fn) -> tuple[float, float]:
    """Wall-clock and CPU seconds of `fn()`. At one thread both models compute in the calling
    thread, so its CPU time is their work without the waits a shared machine adds."""
    started, cpu = time.perf_counter(), time.thread_time()
    fn()
    return time.perf_counter() - started, time.thread_time() - cpu


def bench_embedded(nlu, sources: list[str], repeats: int) -> tuple[dict, list[NluPrediction]]:
    """Latency per utterance (greedy, beam 4) and batch throughput of the real pipeline,
    and its beam-4 predictions."""
    result = {}
    for beams in (1, 4):
        nlu.predict_detailed(sources[:2], num_beams=beams)  # warm-up
        times = [_time(lambda s=s: nlu.predict_detailed([s], num_beams=beams)) for _ in range(repeats) for s in sources]
        result[beams] = {"p50": _percentile(times, 0.5), "p95": _percentile(times, 0.95)}
        batch_time = min(_time(lambda: nlu.predict_detailed(sources * 4, num_beams=beams)) for _ in range(2))
        result[beams]["throughput"] = len(sources) * 4 / batch_time
    return result, nlu.predict_detailed(sources, num_beams=4)


def t5_lengths(sources: list[str], predictions: list[NluPrediction],
               vocabulary: Path = T5_VOCABULARY) -> tuple[list[int], list[int], list[int]]:
    """What a T5 model needs for each source, in `vocabulary`'s tokens (eos included): the
    input `p | utterance`, the chosen meaning as the T5 decoder writes it (`carry # apple`),
    and the final target text (what a model trained on full targets, Constantin et al.'s,
    writes). Independent of the kind of model that made `predictions`."""
    tokenizer = Tokenizer(vocabulary)
    inputs = tokenizer.encode([normalize_source(s, BASELINE_INPUT) for s in sources])
    meanings = [output_to_model_text(p.meaning.format() if p.meaning is not None else p.raw) for p in predictions]
    # lower-cased: the scratch vocabulary has no capitals and would spell them as bytes
    targets = [p.text.lower() for p in predictions]
    return ([len(row) for row in inputs], [len(row) for row in tokenizer.encode(meanings)],
            [len(row) for row in tokenizer.encode(targets)])


def bench_baseline(arch: dict, input_lengths: list[int], output_lengths: list[int], count: int,
                   batch_rows: int, between: Callable[[], None] | None = None) -> dict:
    """HF generate on a random-weight T5 of this architecture, same lengths as the embedded run.
    `between` runs after each timed beam-4 utterance: it times ours there, so the ratio
    compares two models that saw the same load of the machine."""
    import torch
    from transformers import T5Config, T5ForConditionalGeneration

    torch.manual_seed(0)
    model = T5ForConditionalGeneration(T5Config(**arch, decoder_start_token_id=0, pad_token_id=0,
                                                eos_token_id=1)).eval()
    params = sum(p.numel() for p in model.parameters())
    result: dict = {"params": params}
    cases = list(zip(input_lengths, output_lengths))[:count]

    def run(rows: list[tuple[int, int]], beams: int) -> None:
        width = max(n for n, _ in rows)
        ids = torch.randint(3, arch["vocab_size"], (len(rows), width))
        mask = torch.zeros_like(ids)
        for row, (n, _) in enumerate(rows):
            mask[row, :n] = 1
        new = max(m for _, m in rows)
        with torch.inference_mode():
            model.generate(input_ids=ids, attention_mask=mask, num_beams=beams, do_sample=False,
                           min_new_tokens=new, max_new_tokens=new)

    for beams in (1, 4):
        run(cases[:1], beams)  # warm-up
        times, cpu = [], []
        for case in cases:
            wall, used = _timed(lambda c=case: run([c], beams))
            times.append(wall)
            cpu.append(used)
            if between is not None and beams == 4:
                between()
        batch = (cases * ((batch_rows // len(cases)) + 1))[:batch_rows]
        batch_time = _time(lambda: run(batch, beams))
        result[beams] = {"p50": _percentile(times, 0.5), "p95": _percentile(times, 0.95),
                         "p95_cpu": _percentile(cpu, 0.95), "throughput": len(batch) / batch_time}
    del model
    return result


def main(argv: list[str] | None = None) -> int:
    return script_main("bench_nlu.py", __doc__.splitlines()[0], add_arguments, run, argv)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--model", default=None, metavar="DIR|NAME", help=MODEL_HELP)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions (t5-large: 2 utterances)")
    parser.add_argument("--threads", type=threads(), default=2,
                        help="CPU threads of ours (ONNX Runtime) and of the T5 baselines (torch)")
    parser.add_argument("--no-large", action="store_true", help="skip the t5-large architecture")
    parser.add_argument("--json", default=None, help="also write the numbers to this JSON file")
    parser.add_argument("--cold-runs", type=count(0, 100), default=3, metavar="N",
                        help="fresh predict processes timed against fresh torch imports (0: skip)")


def _load(model: str | None):
    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.loading import load_nlu

    try:
        return load_nlu(model)
    except CheckpointError as error:
        raise BenchError(str(error)) from None


def _baselines(args, nlu, lengths: tuple[list[int], list[int], list[int]],
               console) -> tuple[list, dict[str, float], dict[str, float]]:
    """The t5 architectures' rows, and ours' beam-4 p95 timed beside each of them (wall
    clock, and CPU time)."""
    in_lengths, out_lengths, target_lengths = lengths
    rows = []
    beside: dict[str, list[tuple[float, float]]] = {}  # ours' beam-4 times taken between a baseline's runs

    def timer(name: str) -> Callable[[], None]:
        beside[name] = []
        return lambda: beside[name].extend(_timed(lambda s=s: nlu.predict_detailed([s], num_beams=4))
                                           for s in SOURCES)

    small = bench_baseline(T5_SMALL, in_lengths, out_lengths, 6 if args.quick else len(SOURCES), 16,
                           between=timer("t5-small"))
    rows.append(("t5-small", small["params"], small))
    console.print("t5-small done")
    if not args.no_large:
        large = bench_baseline(T5_LARGE, in_lengths, out_lengths, 2 if args.quick else 4, 4 if args.quick else 8,
                               between=timer("t5-large"))
        rows.append(("t5-large", large["params"], large))
        full = bench_baseline(T5_LARGE, in_lengths, target_lengths, 2 if args.quick else 4, 4 if args.quick else 8,
                              between=timer("t5-large full"))
        rows.append(("t5-large full", full["params"], full))
        console.print("t5-large done")
    return rows, {name: _percentile([wall for wall, _ in times], 0.95) for name, times in beside.items()}, \
        {name: _percentile([cpu for _, cpu in times], 0.95) for name, times in beside.items()}


def _latency_table(rows: list, ours: dict, ours_beside: dict[str, float]):
    from rich.table import Table

    table = Table(title="NLU latency per utterance (ms) and batch throughput (utterances/s)")
    for column in ("model", "params", "greedy p50", "greedy p95", "beam4 p50", "beam4 p95",
                   "batch greedy/s", "batch beam4/s", "beam4 p95 ratio"):
        table.add_column(column, justify="right" if column != "model" else "left")
    for name, count, numbers in rows:
        base = ours_beside.get(name, ours[4]["p95"])
        table.add_row(
            name, f"{count / 1e6:.1f}M",
            f"{numbers[1]['p50'] * 1e3:.1f}", f"{numbers[1]['p95'] * 1e3:.1f}",
            f"{numbers[4]['p50'] * 1e3:.1f}", f"{numbers[4]['p95'] * 1e3:.1f}",
            f"{numbers[1]['throughput']:.1f}", f"{numbers[4]['throughput']:.1f}",
            f"{numbers[4]['p95'] / base:.1f}x",
        )
    return table


def _verdict(rows: list, ours: dict, ours_beside: dict[str, float], with_large: bool,
             ours_cpu: dict[str, float] | None = None) -> str:
    target_ok = ours[4]["p95"] <= 0.030
    verdict = f"beam-4 p95 {ours[4]['p95'] * 1e3:.1f} ms ({'meets' if target_ok else 'misses'} <= 30 ms)"
    if with_large:
        for name, _, numbers in rows[-2:]:
            ratio = numbers[4]["p95"] / ours_beside[name]
            verdict += (f"; {ratio:.0f}x faster than {name} at beam-4 p95 (ours {ours_beside[name] * 1e3:.1f} ms "
                        f"beside it; {'meets' if ratio >= TARGET_RATIO else 'misses'} >= {TARGET_RATIO}x)")
            if ours_cpu and name in ours_cpu and "p95_cpu" in numbers[4]:
                verdict += (f" [CPU time: {numbers[4]['p95_cpu'] / ours_cpu[name]:.0f}x, ours "
                            f"{ours_cpu[name] * 1e3:.1f} ms]")
    return verdict


def _write_json(path: str, rows: list, ours_beside: dict[str, float], cold=None,
                ours_cpu: dict[str, float] | None = None) -> None:
    import json
    from dataclasses import asdict

    report = {name: {"params": count, **{str(k): v for k, v in numbers.items() if k != "params"}}
              for name, count, numbers in rows}
    for name, p95 in ours_beside.items():
        report[name]["ours_beam4_p95_beside"] = p95
        if ours_cpu and name in ours_cpu:
            report[name]["ours_beam4_p95_cpu_beside"] = ours_cpu[name]
    if cold is not None:
        report["cold_start"] = {**asdict(cold), "ratio": cold.ratio}
    Path(path).write_text(json.dumps(report, indent=2))


def run(args) -> int:
    import torch
    from rich.console import Console

    from dialog_agent.bench.cold_start import cold_start, cold_start_table, cold_start_verdict

    console = Console()
    cold = None
    if args.cold_runs > 0:  # first, while this process is still small and the machine quiet
        cold = cold_start(args.model, args.cold_runs)
        console.print(cold_start_table(cold))
        console.print(cold_start_verdict(cold))
    from dialog_agent.nlu.threads import set_threads

    set_threads(args.threads)  # ours (ONNX Runtime) and torch's (the baselines), torch being loaded
    nlu = _load(args.model)
    params = nlu.parameter_count()
    console.print(f"threads {torch.get_num_threads()}, {len(SOURCES)} utterances, torch {torch.__version__} "
                  f"(the baselines; ours: {type(nlu).__name__})")
    ours, predictions = bench_embedded(nlu, SOURCES, repeats=2 if args.quick else 5)
    own_in, own_out = nlu.lengths(SOURCES, num_beams=4)
    lengths = t5_lengths(SOURCES, predictions)
    console.print(f"{type(nlu).__name__} done: its own input tokens mean {statistics.mean(own_in):.1f}, "
                  f"output tokens mean {statistics.mean(own_out):.1f}; T5 baselines: input "
                  f"{statistics.mean(lengths[0]):.1f}, output {statistics.mean(lengths[1]):.1f}, "
                  f"full target {statistics.mean(lengths[2]):.1f}")
    baseline_rows, ours_beside, ours_cpu = _baselines(args, nlu, lengths, console)
    rows = [("ours" if args.model is None else Path(args.model).name, params, ours), *baseline_rows]
    console.print(_latency_table(rows, ours, ours_beside))
    console.print(f"ours: {type(nlu).__name__}.predict_detailed (full pipeline); t5-small / t5-large: "
                  "random-weight architectures, HF generate, the T5 tokens of the same inputs and of the meaning "
                  "ours chose; 't5-large full': as many output tokens as the final target text has (what the "
                  "model of Constantin et al., trained on full targets, writes); ratio = model / ours, both "
                  "at beam-4 p95, ours timed on all utterances after each of that model's beam-4 runs (the "
                  "same load of the machine for both); [CPU time]: the same ratio of the 95th percentiles of "
                  "CPU time (one thread: the work, without the waits of a shared machine)")
    console.print(_verdict(rows, ours, ours_beside, not args.no_large, ours_cpu))
    if args.json:
        _write_json(args.json, rows, ours_beside, cold, ours_cpu)
    return 0


if __name__ == "__main__":
    sys.exit(main())
