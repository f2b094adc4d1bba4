"""Evaluate an NLU checkpoint on a dataset split, a JSONL file or the paper's parallel files:
Table 4 metrics + malformed outputs."""
from __future__ import annotations

import time
from contextlib import contextmanager
from typing import Any, Callable, Iterator

from training.eval_data import EvalSet
from training.metrics import METRICS, SUBSETS, NluReport, score


Progress = Callable[[int, int], None]  # (samples decoded so far, samples in all)


class _CountingDecoder:
    """The NLU's decoder, reporting how many rows each beam call decoded. Why a wrapper:
    the predictions must come from one `predict_detailed` call (its length-sorted batches
    decide the exact outputs), so progress is read where the batches are decoded."""

    def __init__(self, decoder: Any, on_rows: Callable[[int], None]) -> None:
        self._decoder, self._on_rows = decoder, on_rows

    def beam(self, input_ids, *args, **kwargs):
        out = self._decoder.beam(input_ids, *args, **kwargs)
        self._on_rows(len(input_ids))
        return out

    def __getattr__(self, name: str) -> Any:
        return getattr(self._decoder, name)


@contextmanager
def _reporting(nlu: Any, total: int, progress: Progress | None) -> Iterator[None]:
    decoder = getattr(nlu, "decoder", None)
    if progress is None or decoder is None:
        yield
        return
    done = 0

    def on_rows(rows: int) -> None:
        nonlocal done
        done += rows
        progress(done, total)

    progress(0, total)
    nlu.decoder = _CountingDecoder(decoder, on_rows)
    try:
        yield
    finally:
        nlu.decoder = decoder


def evaluate(nlu, data: EvalSet, *, num_beams: int = 4, batch_size: int = 32,
             progress: Progress | None = None) -> tuple[NluReport, dict]:
    """Run `nlu` over the pairs; returns the report and run info (file, seconds, beams).
    `progress(done, total)` is called as batches are decoded (for a progress bar)."""
    started = time.perf_counter()
    with _reporting(nlu, len(data.sources), progress):
        predictions = nlu.predict_detailed(list(data.sources), num_beams=num_beams,
                                           batch_size=batch_size)
    seconds = time.perf_counter() - started
    report = score(data.sources, data.references, [p.text for p in predictions], getattr(nlu, "domain", None))
    info = {"file": data.origin, "samples": len(data.sources), "beams": num_beams, "seconds": round(seconds, 2),
            "fallback_rank_used": sum(p.rank > 0 for p in predictions),
            "mended": sum(p.mended_from is not None for p in predictions)}
    return report, info


def report_table(report: NluReport, title: str):
    """The rich table of Table 4 (accuracies in percent, n per subset)."""
    from rich.table import Table

    table = Table(title=title)
    table.add_column("subset")
    table.add_column("n", justify="right")
    for name in ("complete", "action", "1st obj.", "2nd obj."):
        table.add_column(name, justify="right")
    for subset in SUBSETS:
        tally = report.tallies[subset]
        cells = []
        for metric in METRICS:
            value = tally.accuracy(metric)
            cells.append("-" if value is None else f"{value:.1f}")
        table.add_row(subset, str(tally.n), *cells)
    return table
