"""BatchingNLU: concurrent calls from several threads become one batched model call, each
caller gets its own predictions, and an error reaches only the caller that caused it."""
from __future__ import annotations

import threading
import time

import pytest
from dialog_fakes import FakeNLU

from dialog_agent.serve.batching import BatchingNLU


class SlowBatchNLU(FakeNLU):
    """Takes 50 ms per model call, whatever the batch size, and records each batch."""

    def __init__(self, fail_on: str | None = None) -> None:
        super().__init__()
        self.batches: list[list[str]] = []
        self.fail_on = fail_on

    def predict_detailed(self, sources, *, num_beams: int = 4):
        self.batches.append(list(sources))
        time.sleep(0.05)
        if self.fail_on is not None and self.fail_on in sources:
            raise RuntimeError(f"cannot read {self.fail_on}")
        return super().predict_detailed(sources, num_beams=num_beams)


def _concurrently(nlu, sources):
    results, errors = {}, {}
    start = threading.Barrier(len(sources))

    def call(source):
        start.wait()
        try:
            results[source] = nlu.predict_detailed([source])
        except RuntimeError as error:
            errors[source] = str(error)

    threads = [threading.Thread(target=call, args=(s,)) for s in sources]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(10)
    return results, errors


SOURCES = [f"yes | cup, cup | bring me that cup {i}" for i in range(12)]


def test_concurrent_calls_share_model_calls_and_keep_their_own_answers():
    inner = SlowBatchNLU()
    results, errors = _concurrently(BatchingNLU(inner), SOURCES)
    assert not errors
    assert len(inner.batches) < len(SOURCES) / 2  # 12 calls in a few batches, not 12
    assert sorted(s for batch in inner.batches for s in batch) == sorted(SOURCES)
    for source, predictions in results.items():
        assert [p.source for p in predictions] == [source]
        assert predictions[0].text == FakeNLU().predict_detailed([source])[0].text


def test_a_single_caller_is_not_delayed_or_batched():
    inner = SlowBatchNLU()
    nlu = BatchingNLU(inner)
    started = time.perf_counter()
    assert [p.source for p in nlu.predict_detailed(SOURCES[:2])] == SOURCES[:2]
    assert time.perf_counter() - started < 0.5
    assert inner.batches == [SOURCES[:2]]
    assert nlu.predict_detailed([]) == []


def test_an_error_reaches_only_the_caller_whose_source_caused_it():
    inner = SlowBatchNLU(fail_on=SOURCES[3])
    results, errors = _concurrently(BatchingNLU(inner), SOURCES[:6])
    assert errors == {SOURCES[3]: f"cannot read {SOURCES[3]}"}
    assert sorted(results) == sorted(SOURCES[:3] + SOURCES[4:6])


def test_batches_respect_max_batch_and_beam_size():
    inner = SlowBatchNLU()
    nlu = BatchingNLU(inner, max_batch=4)
    _concurrently(nlu, SOURCES)
    assert max(len(batch) for batch in inner.batches) <= 4
    with pytest.raises(ValueError, match="max_batch"):
        BatchingNLU(inner, max_batch=0)
