"""The per-frame pipeline: detector only in the hold, votes, scores, early and final answers."""
import pytest
from pointing_support import clean_non_pointing, clean_pointing

from dialog_agent.perception.video.gesture import Phase
from dialog_agent.perception.video.pipeline import PointingPipeline


def run(seq, method="forefinger", margin=0.0, **kw):
    pipe = PointingPipeline(640, 480, method=method, margin=margin, **kw)
    calls, reports = [], []
    for index, kp in enumerate(seq.frames):
        def detect(index=index):
            calls.append(index)
            return seq.detections[index]
        reports.append(pipe.step(kp, detect))
    last = pipe.finish()
    results = [r.result for r in reports if r.result is not None] + ([last] if last else [])
    return reports, results, calls


SEQS = clean_pointing(5, seed=9)


@pytest.mark.parametrize("seq", SEQS, ids=lambda s: s.name)
def test_clean_pointing_gives_one_final_answer_with_the_target(seq):
    _, results, _ = run(seq)
    finals = [r for r in results if r.final]
    assert len(finals) == 1
    assert seq.target_id in [c.id for c in finals[0].candidates]
    assert seq.target_label in finals[0].labels


def test_the_detector_runs_only_during_the_hold():
    seq = SEQS[0]
    reports, _, calls = run(seq)
    assert calls, "the detector never ran"
    assert all(reports[i].phase is Phase.HOLD for i in calls)
    hold_frames = [r.index for r in reports if r.phase is Phase.HOLD and r.line is not None]
    assert calls == hold_frames
    assert len(calls) < len(seq.frames) / 2


def test_detect_every_reuses_boxes_between_detector_runs():
    seq = SEQS[0]
    _, results, calls = run(seq, detect_every=5)
    _, _, every = run(seq)
    assert 0 < len(calls) <= len(every) // 5 + 1
    assert seq.target_label in [r for r in results if r.final][0].labels


def test_an_early_answer_comes_before_the_final_one():
    _, results, _ = run(SEQS[1])
    assert [r.final for r in results] == [False, True]
    assert results[0].frame < results[1].frame


def test_candidate_scores_are_probabilities_best_first():
    for seq in SEQS:
        _, results, _ = run(seq, margin=40.0)
        final = [r for r in results if r.final][0]
        scores = [c.score for c in final.candidates]
        assert all(0.0 < s <= 1.0 for s in scores)
        assert sum(scores) <= 1.0 + 1e-9
        assert scores == sorted(scores, reverse=True)


def test_a_margin_never_loses_candidates():
    for seq in SEQS:
        _, plain, _ = run(seq, margin=0.0)
        _, wide, _ = run(seq, margin=30.0)
        ids = {c.id for c in [r for r in plain if r.final][0].candidates}
        wide_ids = {c.id for c in [r for r in wide if r.final][0].candidates}
        assert ids <= wide_ids


@pytest.mark.parametrize("seq", [s for s in clean_non_pointing(10) if s.kind in ("rest", "wave", "sweep")],
                         ids=lambda s: s.name)
def test_no_answer_and_no_detector_without_pointing(seq):
    _, results, calls = run(seq)
    assert results == [] and calls == []


def test_unknown_method_is_refused():
    with pytest.raises(ValueError, match="forefinger"):
        PointingPipeline(640, 480, method="elbow")
