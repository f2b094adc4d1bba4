"""`dialog-agent eval` reads the paper's parallel files and source/target JSONL, and prints
Table 4 with its subsets; bad files give one clear line (no traceback)."""
from __future__ import annotations

import json
from dataclasses import dataclass

import pytest

from cli.main import main

ROWS = [  # source, reference, what the fake model answers
    ("no |  | open the fridge", "open fridge", "open fridge"),
    ("yes | cup | wash this", "wash #cup", "wash #cup"),
    ("yes | cup, bowl | take that", "Please point exactly to the object you refer to or describe it.",
     "take #cup"),
    ("no |  | pour the milk into the bowl", "pour milk, bowl", "pour milk, cup"),
]


@dataclass
class _Prediction:
    text: str
    rank: int = 0
    mended_from: str | None = None


class _FakeNlu:
    """Answers from a table, so the test checks the reading and scoring, not a model."""

    fit_checks = True

    def __init__(self, answers: dict[str, str]) -> None:
        self.answers = answers
        self.seen: list[str] = []

    def predict_detailed(self, sources, num_beams=4, batch_size=32):
        self.seen.extend(sources)
        return [_Prediction(self.answers.get(s, "")) for s in sources]


@pytest.fixture
def fake(monkeypatch):
    import dialog_agent.nlu.loading as loading

    nlu = _FakeNlu({s: p for s, _, p in ROWS})
    monkeypatch.setattr(loading, "load_nlu", lambda model=None, encoder_precision=None, domain=None: nlu)
    return nlu


def _write_parallel(prefix, rows=ROWS):
    prefix.with_name(prefix.name + ".source").write_text("".join(s + "\n" for s, _, _ in rows), encoding="utf-8")
    prefix.with_name(prefix.name + ".target").write_text("".join(t + "\n" for _, t, _ in rows), encoding="utf-8")


def _json_report(capsys, argv) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _expect_table(report: dict) -> None:
    subsets = report["subsets"]
    assert report["total"] == 4
    assert subsets["all"]["complete"] == 50.0 and subsets["all"]["action"] == 75.0
    assert subsets["pointing yes"]["n"] == 2 and subsets["pointing no"]["n"] == 2
    assert subsets["API call"]["n"] == 3 and subsets["clarification"]["n"] == 1
    assert subsets["API call"]["obj2"] == 0.0 and subsets["clarification"]["complete"] == 0.0


def test_parallel_prefix(tmp_path, fake, capsys):
    _write_parallel(tmp_path / "test.gold")
    _expect_table(_json_report(capsys, ["eval", "--data", str(tmp_path / "test.gold")]))
    assert fake.seen == [s for s, _, _ in ROWS]
    _expect_table(_json_report(capsys, ["eval", "--data", str(tmp_path / "test.gold.source")]))


def test_parallel_source_and_target_options(tmp_path, fake, capsys):
    _write_parallel(tmp_path / "set")
    report = _json_report(capsys, ["eval", "--source", str(tmp_path / "set.source"),
                                   "--target", str(tmp_path / "set.target")])
    _expect_table(report)


def test_jsonl_with_only_source_and_target(tmp_path, fake, capsys):
    path = tmp_path / "pairs.jsonl"
    path.write_text("".join(json.dumps({"source": s, "target": t}) + "\n" for s, t, _ in ROWS), encoding="utf-8")
    _expect_table(_json_report(capsys, ["eval", "--data", str(path)]))


def test_table_lists_every_subset_and_limit_cuts(tmp_path, fake, capsys):
    _write_parallel(tmp_path / "set")
    assert main(["eval", "--data", str(tmp_path / "set")]) == 0
    out = capsys.readouterr().out
    for name in ("complete", "action", "1st obj.", "2nd obj.", "pointing yes", "pointing no", "API call",
                 "clarification"):
        assert name in out
    assert _json_report(capsys, ["eval", "--data", str(tmp_path / "set"), "--limit", "2"])["total"] == 2


def test_reference_outside_the_grammar_is_scored_as_written(tmp_path, fake, capsys):
    rows = [("yes | cup, knife | cut it with this", "cut #cup, knife, board", "cut #cup, knife")]
    fake.answers[rows[0][0]] = rows[0][2]
    _write_parallel(tmp_path / "odd", rows)
    report = _json_report(capsys, ["eval", "--data", str(tmp_path / "odd")])
    assert report["off_grammar_references"] == 1
    assert report["subsets"]["all"]["complete"] == 0.0
    assert report["subsets"]["all"]["action"] == 100.0 and report["subsets"]["all"]["obj2"] == 100.0


@pytest.mark.parametrize("damage, message", [
    ("missing_target", "set.target: no such file"),
    ("misaligned", "has 4 lines but"),
    ("empty_line", "set.source:2: empty line"),
    ("bad_source", "set.source:3: pointing flag"),
])
def test_bad_parallel_files_give_one_line(tmp_path, fake, capsys, damage, message):
    _write_parallel(tmp_path / "set")
    source, target = tmp_path / "set.source", tmp_path / "set.target"
    lines = source.read_text().splitlines()
    if damage == "missing_target":
        target.unlink()
    elif damage == "misaligned":
        target.write_text("\n".join(target.read_text().splitlines()[:3]) + "\n")
    elif damage == "empty_line":
        source.write_text("\n".join([lines[0], "", *lines[2:]]) + "\n")
    else:
        source.write_text("\n".join([*lines[:2], "maybe | cup | take that", lines[3]]) + "\n")
    assert main(["eval", "--data", str(tmp_path / "set")]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_conflicting_or_missing_inputs(tmp_path, fake, capsys):
    _write_parallel(tmp_path / "set")
    assert main(["eval", "--data", str(tmp_path / "set"), "--source", str(tmp_path / "set.source")]) == 2
    assert "not both" in capsys.readouterr().err
    assert main(["eval", "--source", str(tmp_path / "set.source")]) == 2
    assert "go together" in capsys.readouterr().err
    assert main(["eval"]) == 2
    assert "nothing to evaluate" in capsys.readouterr().err
    assert main(["eval", "--data", str(tmp_path / "nothing")]) == 2
    assert "no such file, directory or parallel PREFIX" in capsys.readouterr().err
    jsonl = tmp_path / "pairs.jsonl"
    jsonl.write_text(json.dumps({"source": "no |  | open it"}) + "\n")
    assert main(["eval", "--data", str(jsonl)]) == 2
    assert "pairs.jsonl:1: field 'target' missing" in capsys.readouterr().err
