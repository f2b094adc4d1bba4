"""The procedural pointing benchmark and the Table 3 metrics of `dialog-agent eval-pointing`."""
import json

import pytest
from pointing_support import clean_pointing

from cli.main import main
from dialog_agent.perception.video.evaluate import evaluate, f1_score, outcome
from dialog_agent.perception.video.synthetic import (
    DEFAULT_SEED, HEIGHT, NON_POINTING_KINDS, WIDTH, generate,
)


def fingerprint(sequences):
    return [
        (s.name, s.kind, s.hold, s.target_id, [(o.id, o.label, o.bbox) for o in s.objects],
         [sorted(kp.points.items()) for kp in s.frames[::7]],
         [[(d.id, d.bbox) for d in dets] for dets in s.detections[::7]])
        for s in sequences
    ]


def test_same_seed_same_benchmark_other_seed_other_benchmark():
    a, b = generate(6, seed=11), generate(6, seed=11)
    assert fingerprint(a) == fingerprint(b)
    assert fingerprint(generate(6, seed=12)) != fingerprint(a)


def test_benchmark_composition_and_ground_truth():
    seqs = generate(20, seed=DEFAULT_SEED)
    pointing = [s for s in seqs if s.pointing]
    others = [s for s in seqs if not s.pointing]
    assert len(pointing) == 20 and len(others) == 5
    assert {s.kind for s in others} == set(NON_POINTING_KINDS)
    for s in pointing:
        assert s.target_label is not None
        first, last = s.hold
        assert 0 < first <= last < len(s.frames)
        assert len(s.detections) == len(s.frames)
        ids = [o.id for o in s.objects]
        assert len(ids) == len(set(ids)) >= 3
        for o in s.objects:
            x1, y1, x2, y2 = o.bbox
            assert 0 <= x1 < x2 <= WIDTH and 0 <= y1 < y2 <= HEIGHT
    assert any("same_line" in s.info["cases"] for s in pointing)
    assert any("near_line" in s.info["cases"] for s in pointing)


@pytest.mark.parametrize("labels, target, expected", [
    (["apple"], "apple", "exact"),
    (["apple", "bowl"], "apple", "include"),
    (["apple", "apple"], "apple", "include"),  # a multiset: two apples are ambiguous
    (["bowl"], "apple", "others"),
    (["bowl", "cup"], "apple", "others"),
    ([], "apple", "none"),
])
def test_outcome_classes_of_table_3(labels, target, expected):
    assert outcome(labels, target) == expected


@pytest.mark.parametrize("row", [
    # paper Table 3: F1, exact, include, others (percent)
    (42.6, 6.59, 32.42, 43.96),  # forearm
    (50.1, 8.24, 37.92, 38.46),  # forearm+
    (56.9, 9.34, 42.85, 30.77),  # forefinger
    (63.0, 3.30, 54.39, 26.92),  # forefinger+
    (68.7, 68.7, 0.0, 31.3),  # human: every answer names one object
])
def test_f1_definition_reproduces_the_papers_table_3(row):
    f1, exact, include, others = (v / 100 for v in row)
    assert f1_score(exact, include, others) == pytest.approx(f1, abs=0.006)


def test_clean_benchmark_is_solved_by_the_forefinger_and_not_by_chance():
    seqs = clean_pointing(12, seed=4)
    scores = evaluate(seqs, "forefinger", margin=0.0)
    assert scores.exact + scores.include >= 0.9
    assert scores.samples == 12 and scores.non_pointing == 0
    assert scores.detector_frames < 0.5  # the detector runs only during holds


def test_eval_pointing_json(capsys):
    assert main(["eval-pointing", "--n", "8", "--json", "--methods", "forefinger,forearm"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["seed"] == DEFAULT_SEED and data["pointing"] == 8 and data["non_pointing"] == 2
    rows = [(r["method"], r["margin"]) for r in data["methods"]]
    assert rows == [("forefinger", 0.0), ("forefinger", 20.0), ("forearm", 0.0), ("forearm", 20.0)]
    for r in data["methods"]:
        assert r["exact"] + r["include"] + r["others"] + r["none"] == pytest.approx(1.0)
        assert 0.0 <= r["false_positive_rate"] <= 1.0


def test_eval_pointing_table(capsys):
    assert main(["eval-pointing", "--n", "4", "--methods", "forefinger", "--margin", "15"]) == 0
    out = capsys.readouterr().out
    assert "forefinger+" in out and "Exact" in out and "FP rate" in out


@pytest.mark.parametrize("argv, message", [
    (["--methods", "elbow"], "--methods"),
])
def test_eval_pointing_bad_options_are_one_line_errors(capsys, argv, message):
    assert main(["eval-pointing", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


@pytest.mark.parametrize("argv, message", [
    (["--n", "0"], "argument --n: expected an integer in 1..1000000, got '0'"),
    (["--margin", "-1"], "argument --margin: expected a number in 0..10000, got '-1'"),
])
def test_eval_pointing_numbers_outside_their_range_are_refused_by_argparse(capsys, argv, message):
    with pytest.raises(SystemExit) as stop:
        main(["eval-pointing", f"{argv[0]}={argv[1]}"])
    assert stop.value.code == 2
    assert message in capsys.readouterr().err
