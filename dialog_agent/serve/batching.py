"""Micro-batching for the NLU: concurrent `predict_detailed` calls become one batched call.

Why: the models decode a batch of sources much faster than the same sources one by one
(`dialog-agent bench nlu`), and a server with many conversations has many turns waiting at
once. `BatchingNLU` has the interface the dialog manager calls, so each conversation still
sees its own answers, in its own thread.

How (no timer, no extra thread): the first caller becomes the leader and runs the model on
everything queued at that moment; callers that arrive meanwhile queue up and go in the
leader's next batch. When the leader's own sources are done it hands the lead to the oldest
waiting caller. With one client a call runs at once (no added wait); under load batches grow
by themselves. A batch that fails is re-run one call at a time, so an error reaches only the
caller whose sources caused it.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Any, Sequence

from dialog_agent.nlu.base import NLU, NluPrediction

DEFAULT_MAX_BATCH = 32  # sources per model call


@dataclass
class _Call:
    sources: list[str]
    num_beams: int
    wake: threading.Event = field(default_factory=threading.Event)
    leader: bool = False
    done: bool = False
    result: list[NluPrediction] | None = None
    error: BaseException | None = None


class BatchingNLU:
    """Wraps an NLU; thread-safe; `batches` and `batched_calls` count what it did."""

    def __init__(self, inner: NLU, *, max_batch: int = DEFAULT_MAX_BATCH) -> None:
        if max_batch < 1:
            raise ValueError(f"max_batch: expected a whole number >= 1, got {max_batch!r}")
        self.inner = inner
        self.max_batch = max_batch
        self.batches = 0
        self.batched_calls = 0
        self._lock = threading.Lock()
        self._queue: list[_Call] = []
        self._busy = False

    def __getattr__(self, name: str) -> Any:  # card, tokenizer, ...: the inner model's
        if name == "inner":
            raise AttributeError(name)
        return getattr(self.inner, name)

    def predict_detailed(self, sources: Sequence[str], *, num_beams: int = 4) -> list[NluPrediction]:
        call = _Call(list(sources), num_beams)
        if not call.sources:
            return []
        with self._lock:
            self._queue.append(call)
            if not self._busy:
                self._busy = True
                call.leader = True
        if not call.leader:
            call.wake.wait()  # done, or promoted to leader
        if not call.done:
            self._lead(call)
        if call.error is not None:
            raise call.error
        assert call.result is not None
        return call.result

    def predict(self, sources: Sequence[str], *, num_beams: int = 4) -> list[str]:
        return [p.text for p in self.predict_detailed(sources, num_beams=num_beams)]

    def _lead(self, own: _Call) -> None:
        try:
            while not own.done:
                self._run(self._take())
        finally:
            with self._lock:
                if self._queue:
                    successor = self._queue[0]
                    successor.leader = True
                    successor.wake.set()
                else:
                    self._busy = False

    def _take(self) -> list[_Call]:
        """The oldest queued calls with the same beam size, up to `max_batch` sources (at
        least one call, however long)."""
        with self._lock:
            first = self._queue[0]
            batch, size = [], 0
            for call in self._queue:
                if call.num_beams != first.num_beams:
                    continue
                if batch and size + len(call.sources) > self.max_batch:
                    break
                batch.append(call)
                size += len(call.sources)
            taken = set(map(id, batch))
            self._queue = [c for c in self._queue if id(c) not in taken]
            return batch

    def _run(self, batch: list[_Call]) -> None:
        sources = [s for call in batch for s in call.sources]
        try:
            predictions = list(self.inner.predict_detailed(sources, num_beams=batch[0].num_beams))
            if len(predictions) != len(sources):
                raise ValueError(f"the NLU returned {len(predictions)} outputs for "
                                 f"{len(sources)} sources")
        except Exception as error:
            if len(batch) == 1:
                self._finish(batch[0], None, error)
                return
            for call in batch:  # find the call that fails; the others still get answers
                self._run([call])
            return
        self.batches += 1
        self.batched_calls += len(batch)
        start = 0
        for call in batch:
            self._finish(call, predictions[start:start + len(call.sources)], None)
            start += len(call.sources)

    @staticmethod
    def _finish(call: _Call, result: list[NluPrediction] | None,
                error: BaseException | None) -> None:
        call.result, call.error, call.done = result, error, True
        call.wake.set()
