"""Evaluate an NLU checkpoint on a dataset split, a JSONL file or the paper's parallel files:
Table 4 metrics + malformed outputs."""
from __future__ import annotations

import time

from training.eval_data import EvalSet
from training.metrics import METRICS, SUBSETS, NluReport, score


def evaluate(nlu, data: EvalSet, *, num_beams: int = 4, batch_size: int = 32) -> tuple[NluReport, dict]:
    """Run `nlu` over the pairs; returns the report and run info (file, seconds, beams)."""
    started = time.perf_counter()
    predictions = nlu.predict_detailed(list(data.sources), num_beams=num_beams, batch_size=batch_size)
    seconds = time.perf_counter() - started
    report = score(data.sources, data.references, [p.text for p in predictions])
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
