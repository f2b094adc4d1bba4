"""`dialog-agent data slices`: one generated test-set slice per failure class, each holding
only samples of its class, from the validation narrations, the same bytes for the same seed."""
import json
import re

from cli.main import main
from dialog_agent.decision import decide
from dialog_agent.lexicon import resolve_hint
from dialog_agent.nlu_io import parse_meaning, parse_source
from dialog_agent.paths import epic_dir
from nlu_data.language import language
from nlu_data.narrations import read_narrations
from nlu_data.slices import SLICES, generate_slice


def _rows(path):
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]


def test_every_slice_is_written_and_holds_its_class(tmp_path, capsys):
    assert main(["data", "slices", "--out", str(tmp_path), "--size", "40"]) == 0
    assert "names.jsonl" in capsys.readouterr().out
    validation = {n.text for n in read_narrations(epic_dir() / "validation_narrations.csv")}
    for name in SLICES:
        rows = _rows(tmp_path / f"{name}.jsonl")
        assert len(rows) == 40 and len({r["source"] for r in rows}) == 40, name
        for row in rows:
            source = parse_source(row["source"])
            assert decide(source.pointing, source.labels, parse_meaning(row["meaning"]), resolve_hint).text == row["target"]
            assert row["narration"] in validation, row
    names = _rows(tmp_path / "names.jsonl")
    people = set(language()["person_names"])
    assert all(any(a.lower() in {p.lower() for p in people} for a in parse_meaning(r["meaning"]).args) for r in names)
    # as the user wrote it: "Maria" stays "Maria" unless the whole request was lower-cased
    assert any(a in people for r in names for a in parse_meaning(r["meaning"]).args)
    contents = _rows(tmp_path / "contents.jsonl")
    assert all(r["pointed_slot"] == 1 and parse_meaning(r["meaning"]).grounded_index == 1 for r in contents)


def test_same_seed_same_slice_other_seed_other_slice():
    first = [s.as_dict() for s in generate_slice(epic_dir(), "vocatives_adjuncts", 30, seed=3)]
    assert first == [s.as_dict() for s in generate_slice(epic_dir(), "vocatives_adjuncts", 30, seed=3)]
    assert first != [s.as_dict() for s in generate_slice(epic_dir(), "vocatives_adjuncts", 30, seed=4)]


def test_words_said_besides_the_request_are_no_argument():
    """A vocative, a benefactive or a background sentence names nobody's object: "bring the
    honey, honey" is never written, every argument is said exactly once."""
    for name in ("vocatives_adjuncts", "backgrounds"):
        for sample in generate_slice(epic_dir(), name, 60, seed=1):
            said = re.findall(r"[a-z0-9']+", parse_source(sample.source).utterance.lower())
            for arg in parse_meaning(sample.meaning).args:
                words = arg.lstrip("#").lower().split()
                if words:
                    assert sum(said[i:i + len(words)] == words for i in range(len(said))) == 1, sample


def test_unknown_slice_and_existing_file_are_one_line_errors(tmp_path, capsys):
    assert main(["data", "slices", "--out", str(tmp_path), "--only", "nonsense"]) == 2
    err = capsys.readouterr().err.strip()
    assert "nonsense" in err and "\n" not in err
    assert main(["data", "slices", "--out", str(tmp_path), "--only", "typos", "--size", "5"]) == 0
    capsys.readouterr()
    assert main(["data", "slices", "--out", str(tmp_path), "--only", "typos", "--size", "5"]) == 2
    assert "--overwrite" in capsys.readouterr().err
